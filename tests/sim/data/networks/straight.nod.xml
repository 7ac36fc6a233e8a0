<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight 1 km road along +x. -->
<nodes>
  <node id="J0" x="0" y="0" type="priority"/>
  <node id="J1" x="1000" y="0" type="priority"/>
</nodes>
