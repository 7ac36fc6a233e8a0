<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 20:24:39 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="tiny.nod.xml"/>
        <edge-files value="tiny.edg.xml"/>
    </input>

    <output>
        <output-file value="tiny.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,100.00,0.00" origBoundary="0.00,0.00,100.00,0.00" projParameter="!"/>

    <edge id="-E0" from="b" to="a" priority="1">
        <lane id="-E0_0" index="0" speed="13.89" length="100.00" width="3.50" shape="100.00,1.75 0.00,1.75"/>
    </edge>
    <edge id="E0" from="a" to="b" priority="1">
        <lane id="E0_0" index="0" speed="13.89" length="100.00" width="3.50" shape="0.00,-1.75 100.00,-1.75"/>
    </edge>

    <junction id="a" type="dead_end" x="0.00" y="0.00" incLanes="-E0_0" intLanes="" shape="0.00,0.00 0.00,3.50 0.00,0.00"/>
    <junction id="b" type="dead_end" x="100.00" y="0.00" incLanes="E0_0" intLanes="" shape="100.00,0.00 100.00,-3.50 100.00,0.00"/>

</net>
