<?xml version="1.0" encoding="UTF-8"?>
<edges>
  <edge id="E0" from="J0" to="J1" numLanes="1" speed="13.89" width="3.5"/>
</edges>
