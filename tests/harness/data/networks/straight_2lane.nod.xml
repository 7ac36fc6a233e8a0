<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight road, 2000 m along +x. netconvert turns this and straight_2lane.edg.xml into a net. -->
<nodes>
    <node id="n0" x="0.00" y="0.00" type="priority"/>
    <node id="n1" x="2000.00" y="0.00" type="priority"/>
</nodes>
