<?xml version="1.0" encoding="UTF-8"?>
<!-- One-way, one 3.5 m lane each: AB eastbound, BC northbound. -->
<edges>
  <edge id="AB" from="A" to="B" numLanes="1" speed="13.89" width="3.5"/>
  <edge id="BC" from="B" to="C" numLanes="1" speed="13.89" width="3.5"/>
</edges>
