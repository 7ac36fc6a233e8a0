<?xml version="1.0" encoding="UTF-8"?>
<!-- A truncated net file: SUMO must refuse it. -->
<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50">
    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,1000.00,0.00"/>
    <edge id="E0" from="J0" to=
