<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>SubdivWorkbench</name>
  <description>Subdivision surfaces (Catmull-Clark, Doo-Sabin, NURSS, Loop) as parametric features: control cages from Part shapes or meshes, knot spacings and creases per edge, limit meshes and exact B-spline solids for the rest of FreeCAD.</description>
  <version>0.1.0</version>
  <date>2026-12-17</date>
  <maintainer email="subdiv@example.org">SubdivWorkbench authors</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>resources/icons/Workbench.svg</icon>
  <tag>subdivision</tag>
  <tag>surface</tag>
  <tag>mesh</tag>
  <tag>catmull-clark</tag>
  <tag>nurss</tag>
  <tag>b-spline</tag>
  <tag>freeform</tag>
  <content>
    <workbench>
      <name>Subdivision</name>
      <classname>SubdivWorkbenchGui</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/Workbench.svg</icon>
      <freecadmin>0.20</freecadmin>
      <pythonmin>3.9</pythonmin>
      <depend type="python">numpy</depend>
      <depend type="python">scipy</depend>
      <depend type="python">numba</depend>
      <depend type="python">matplotlib</depend>
      <depend type="python" optional="true">openmesh</depend>
    </workbench>
  </content>
</package>
