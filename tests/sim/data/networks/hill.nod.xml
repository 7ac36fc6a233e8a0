<?xml version="1.0" encoding="UTF-8"?>
<!-- 1 km east climbing 50 m: a 5 % grade. -->
<nodes>
  <node id="J0" x="0" y="0" z="0" type="priority"/>
  <node id="J1" x="1000" y="0" z="50" type="priority"/>
</nodes>
