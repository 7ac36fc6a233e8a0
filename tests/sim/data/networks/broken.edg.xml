<?xml version="1.0" encoding="UTF-8"?>
<!-- Refers to a node that straight.nod.xml does not define: netconvert must fail. -->
<edges>
  <edge id="E0" from="J0" to="JX" numLanes="1" speed="13.89" width="3.5"/>
</edges>
