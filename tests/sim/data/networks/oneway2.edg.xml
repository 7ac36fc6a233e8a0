<?xml version="1.0" encoding="UTF-8"?>
<!-- A one-way eastbound edge with two 3.5 m lanes. -->
<edges>
  <edge id="E0" from="J0" to="J1" numLanes="2" speed="13.89" width="3.5"/>
</edges>
