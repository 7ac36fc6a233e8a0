<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight road, 1500 m along +x, for the two-lanes-per-direction scenarios. -->
<nodes>
    <node id="n0" x="0.00" y="0.00" type="priority"/>
    <node id="n1" x="1500.00" y="0.00" type="priority"/>
</nodes>
