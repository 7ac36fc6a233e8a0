<?xml version="1.0" encoding="UTF-8"?>
<!-- Test data: a 100 m straight road. -->
<nodes>
    <node id="a" x="0.00" y="0.00" type="priority"/>
    <node id="b" x="100.00" y="0.00" type="priority"/>
</nodes>
