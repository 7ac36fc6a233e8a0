<?xml version="1.0" encoding="UTF-8"?>
<!-- Test data: one lane each way, 3.5 m wide. -->
<edges>
    <edge id="E0" from="a" to="b" priority="1" numLanes="1" speed="13.89" width="3.5"/>
    <edge id="-E0" from="b" to="a" priority="1" numLanes="1" speed="13.89" width="3.5"/>
</edges>
