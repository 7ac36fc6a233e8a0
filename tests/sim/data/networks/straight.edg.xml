<?xml version="1.0" encoding="UTF-8"?>
<!-- Two-way road, one 3.5 m lane each way: E0 eastbound, -E0 westbound. -->
<edges>
  <edge id="E0" from="J0" to="J1" numLanes="1" speed="13.89" width="3.5"/>
  <edge id="-E0" from="J1" to="J0" numLanes="1" speed="13.89" width="3.5"/>
</edges>
