<?xml version="1.0" encoding="UTF-8"?>
<!-- Two-way road, two 3.5 m lanes per direction, 13.89 m/s (50 km/h). E0 runs n0 -> n1 (+x). -->
<edges>
    <edge id="E0" from="n0" to="n1" priority="1" numLanes="2" speed="13.89" width="3.5"/>
    <edge id="-E0" from="n1" to="n0" priority="1" numLanes="2" speed="13.89" width="3.5"/>
</edges>
