<?xml version="1.0" encoding="UTF-8"?>
<!-- A road with one long left-hand bend: 150 m east, a 90 deg arc of radius 250 m (393 m),
     150 m north. n0 (0, 0) -> n1 (400, 400). -->
<nodes>
    <node id="n0" x="0.00" y="0.00" type="priority"/>
    <node id="n1" x="400.00" y="400.00" type="priority"/>
</nodes>
