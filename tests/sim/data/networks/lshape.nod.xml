<?xml version="1.0" encoding="UTF-8"?>
<!-- An L: 200 m east, then 200 m north. Not at the origin, to show the coordinates are kept. -->
<nodes>
  <node id="A" x="100" y="50" type="priority"/>
  <node id="B" x="300" y="50" type="priority"/>
  <node id="C" x="300" y="250" type="priority"/>
</nodes>
