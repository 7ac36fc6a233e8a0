<?xml version="1.0" encoding="UTF-8"?>
<nodes>
  <node id="J0" x="0" y="0" type="priority"/>
  <node id="J1" x="500" y="0" type="priority"/>
</nodes>
