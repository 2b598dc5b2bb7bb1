<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>SubdivWorkbench</name>
  <description>Subdivision surfaces (Catmull-Clark, Doo-Sabin, NURSS, Loop) as parametric features: control cages from Part shapes or meshes, knot spacings and creases per edge, limit meshes for the rest of FreeCAD.</description>
  <version>0.1.0</version>
  <date>2026-12-12</date>
  <maintainer email="subdiv@example.org">SubdivWorkbench authors</maintainer>
  <license>LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://github.com/subdivworkbench/SubdivWorkbench</url>
  <icon>resources/icons/Workbench.svg</icon>
  <content>
    <workbench>
      <name>Subdivision</name>
      <classname>SubdivWorkbenchGui</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/Workbench.svg</icon>
      <freecadmin>0.20</freecadmin>
      <depend type="python">numpy</depend>
      <depend type="python">scipy</depend>
      <depend type="python">numba</depend>
    </workbench>
  </content>
</package>
