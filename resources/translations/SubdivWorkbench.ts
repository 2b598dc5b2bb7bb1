<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1">
<context>
    <name>App::Property</name>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>B-spline: the exact limit curve; Polyline: the refined polygon</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Cage faces (by number) kept in the topology but left out of the Mesh</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Cage points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Closed control polygon</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Control points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Corner sharpness by cage vertex 'i' (inf = sharp corner)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Counts, time and the last error of the recompute</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Counts, time, continuity and the last error of the recompute</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Crease sharpness by cage edge 'i-j' (direct cage; inf = sharp)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Crease sharpness by cage edge 'i-j' (inf = sharp crease)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Degree of the b-spline scheme</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Draft wire, sketch polygon or shape with one wire: the control polygon</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>How open boundaries are treated</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>How the cage from a Source is numbered (empty: before 'vertexes')</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Knot intervals (empty: uniform): per point for chaikin, per segment for cubic; 0 makes a multiple knot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Knot spacing by cage edge 'i-j' (direct cage)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Knot spacing by cage edge 'i-j' (interval at i; 0 = crease)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Knot spacing of edges without their own value</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Largest distance of the faces to the limit surface (document units; 0 = 1e-4 of the cage size)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Largest normal deviation in degrees (G1 across smooth edges)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Levels below the cage at which extraordinary corners are cut off (higher: smaller approximated corner cells)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/view_surface.py"/>
        <source>Line width of the control cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>Make a solid when the surface is closed</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Number of points of each cage face</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Number of subdivision levels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Open curves of even degree start and end at the end points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Part shape (planar polygon faces), Mesh or SubdivSurface used as cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Point indices of the cage faces, face after face</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Push the points onto the limit surface</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>Refinement levels of the polyline output</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Rule for semi-sharp creases</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/view_surface.py"/>
        <source>Show the control cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Source points closer than this are merged (0: automatic)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>SubdivSurface whose limit surface becomes this shape</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Subdivision scheme</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>What the last recompute made, or why it failed</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/curve.py"/>
        <source>chaikin (quadratic), cubic, or uniform b-spline of any degree</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>SubdivWorkbench</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Along X</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Along Y</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Along Z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Angle</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Apply</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>At (0..1)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Attributes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Axis</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>B-rep depth</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/shape.py"/>
        <source>B-rep of</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Boundary mode</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Boundary mode of new surfaces made in the GUI</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Box select</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Cage colour</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Cage edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Cage primitive</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/progress_dialog.py"/>
        <source>Cancel</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Cancelled</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Clear</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Clear the selection</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Click, Ctrl-click to add or remove; Box / Lasso, then drag in the 3D view</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Colour of crease cage edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Colour of plain cage edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Copy the Source's cage into the surface and remove the link</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Corner</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Corner sharpness of the selected vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Crease colour</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Crease sharpness of the selected edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Create cage primitive</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Delete</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Delete faces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Delete the selected faces (they become boundary)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Detach cage from source</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Detach from source</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Display</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Distance</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Distance from the axis to the tube centre</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Divisions</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Drag a rectangle in the 3D view: the cage elements of the chosen kind inside it are selected (Ctrl: added)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Dragger</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Draw a closed path in the 3D view: the cage elements of the chosen kind inside it are selected (Ctrl: added)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Edge length of the cube cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <location filename="../../SubdivWorkbench/gui/view_surface.py"/>
        <source>Edit cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Errors</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Extrude</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Extrude faces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Extrude the selected faces along their normals by Distance</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Faces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Free (dragger)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Height</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Height along z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Highest subdivision level a surface accepts</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>In XY plane</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>In YZ plane</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>In ZX plane</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Insert an edge loop across the quad ring of the selected edge</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Inset</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Inset faces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Inset the selected faces by Distance</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Knot spacing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Knot spacing (0 = crease)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Knot spacing of the selected edges (NURSS)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Knot spacings apply under NURSS schemes only</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Largest corner-cell depth of new B-rep shapes (the tolerance picks the smallest depth that meets it)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Largest output of a surface recompute (points)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Lasso</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Length</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Levels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Levels of new surfaces made in the GUI</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Limits</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Linked to a source</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Loop cut</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Major radius</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Make the selected faces holes (or show them again)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Maximum level</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Merge</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Merge the two selected vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Merge vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Minor radius</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move by</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move cage points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move the selection by X, Y, Z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move the selection's centroid to X, Y, Z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Move to</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>New surfaces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Number of quads along x</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Number of quads along y</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Output point limit</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Preview level (live editing)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Print the full Python traceback of a failed recompute</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Progress dialog above (points)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Python tracebacks of failed recomputes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads along each edge of a side</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads along the axis</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads along x</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads along y</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads around the axis</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads around the axis (the caps are n-gons)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Quads around the tube</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Radius</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Radius of the cage's rings</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Radius of the tube (below the major radius)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Remove sharpness and knot spacing of the selected edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Reset edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Reshape</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Rings</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Scale</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Scale / rotate</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Scale and rotate the selection about its centroid</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Scale or rotate the selection about its centroid</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <source>Scheme</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Scheme of new surfaces made in the GUI</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Segments</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Selection</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Set corner sharpness</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Set edge sharpness</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Set holes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Set knot spacing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharp corner (inf)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharp crease (inf)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharpness</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharpness and corners are not used by NURSS schemes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharpness of the selected edges (0: smooth)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Sharpness, corners and knot spacings are not used by this scheme</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Show a progress dialog above this many output points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Sides</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Size</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Size along x</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Size along y</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Split edge</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Split the selected edge at At</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/surface.py"/>
        <source>Subdividing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/preferences_page.py"/>
        <location filename="../../SubdivWorkbench/gui/progress_dialog.py"/>
        <source>Subdivision</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/app/preferences.py"/>
        <source>Subdivision level shown while editing the cage live</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Subdivision levels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Subdivision scheme (loop needs triangles; NURSS schemes read knot spacings)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>The cage follows the Source object. Detach it to edit the cage here (the link is removed, one undo step).</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Toggle hole</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Transform cage points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>Where a loop cut or split crosses the edge (0..1)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/panels.py"/>
        <source>Width</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>edges</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>faces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>sharp</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>spacing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_editor_panel.py"/>
        <source>vertices</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_AnalyseScheme</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Eigen-analysis of the local subdivision matrix of:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Eigenvalues of the local subdivision matrix for valences 3-12, the C1 conditions and the characteristic maps (thesis 2.3)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Scheme analysis</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_CageCube</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>A subdivision surface on a cube cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Cage cube</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_CageCylinder</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>A subdivision surface on a capped cylinder cage with chosen sides and segments</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Cage cylinder</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_CagePlane</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>A subdivision surface on an open grid of quads</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Cage plane grid</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_CageTorus</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>A subdivision surface on a torus cage with chosen counts</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Cage torus</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_CurveFromSelection</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Make a subdivision curve (exact limit B-spline) on each selected Draft wire, sketch polygon or other shape with one wire</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/curve_commands.py"/>
        <source>Subdivision curve</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_DetachSource</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Copy the cage of each selected surface's Source into the surface and remove the link, so the cage can be edited (the surface stays the same)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Detach cage from source</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_EditEdges</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Cage edit mode of the selected surface: pick, move and reshape its cage vertices, edges and faces in the 3D view; sharpness, knot spacing, corners and holes in the panel (also by double-click)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Edit cage</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_Export</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Export mesh...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Export subdivision mesh</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Write the selected surface's mesh as STL, OBJ or PLY</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>not written</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ExportCage</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Export cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Export cage...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Write the selected surface's control cage as OBJ (with its creases, corners, holes and knots as tags), OFF or PLY</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ExportShape</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Export B-rep</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Export B-rep...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Write the selected B-rep shape as STEP, IGES or BREP</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>not written</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ImportCage</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Import cage</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Import cage...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/cage_file_commands.py"/>
        <source>Open an OBJ (OpenSubdiv crease, corner, hole and knot tags kept), OFF or PLY cage as a subdivision surface with an editable stored cage</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_Level</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Change subdivision level</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_LevelDown</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Level down</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>One subdivision level less</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_LevelUp</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Level up</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>One more subdivision level</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_MeshByDeviation</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/mesh_commands.py"/>
        <source>Largest chord deviation (document units):</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/mesh_commands.py"/>
        <source>Make a mesh of each selected B-rep shape whose triangles stay within a chord deviation of the surface: few triangles where it is flat, many where it is curved</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/mesh_commands.py"/>
        <source>Mesh by deviation</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_SurfaceFromSelection</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Make a subdivision surface on each selected object (a Part shape with planar polygon faces, a Mesh or another subdivision surface)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Subdivision surface</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ToMesh</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Convert to mesh</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Copy the selected surfaces' limit meshes into plain Mesh features</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ToShape</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Convert to B-rep</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Convert to B-rep solid</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/shape_commands.py"/>
        <source>Make a B-spline shape (a solid for closed cages) that follows each selected subdivision surface</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Subdiv_ToggleCage</name>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Show or hide the control cage of the selected subdivision surfaces</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../SubdivWorkbench/gui/commands.py"/>
        <source>Toggle cage</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Workbench</name>
    <message>
        <location filename="../../InitGui.py"/>
        <source>&amp;Subdivision</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Analysis</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Cage files</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Cage primitives</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Convert</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Create</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Edit</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Export</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>More</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Subdivision</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../InitGui.py"/>
        <source>Subdivision surfaces (Catmull-Clark, Doo-Sabin, NURSS, Loop) as parametric features</source>
        <translation type="unfinished"></translation>
    </message>
</context>
</TS>
