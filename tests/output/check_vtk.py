"""Open a VTK series with real readers and fail on any warning or error.

Usage: check_vtk.py SERIES.pvd EXPECTED_POINTS EXPECTED_CELLS [EXPECTED.json]
With EXPECTED.json ({"field": [values...]}, point fields, a vector field
flattened x, y, z node by node), the last file's fields must hold those
values (to 1e-12 of the field's largest value; exactly for the binary
files' raw data and the ASCII files' round-trip numbers, so any
difference is a misplaced or misread value).
Exit status 0: every reader found opened every file cleanly; 3: no reader
is installed (the calling test skips); anything else: a failure, printed.
VTK also logs some complaints straight to stderr, so the caller treats any
output on stderr as a failure too.
"""
import os
import sys
import xml.etree.ElementTree as ET

pvd, points, cells = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
expected = None
if len(sys.argv) > 4:
    import json
    with open(sys.argv[4]) as f:
        expected = json.load(f)
directory = os.path.dirname(pvd)
root = ET.parse(pvd).getroot()
assert root.tag == "VTKFile" and root.get("type") == "Collection", root.attrib
files = [d.get("file") for d in root.iter("DataSet")]
times = [float(d.get("timestep")) for d in root.iter("DataSet")]
assert files and times == sorted(times), (files, times)
readers = []

try:
    import vtk
    readers.append("vtk")
except ImportError:
    vtk = None
try:
    import meshio
    readers.append("meshio")
except ImportError:
    meshio = None
if not readers:
    print("no VTK reader (python3 -m pip install vtk meshio)")
    sys.exit(3)

problems = []
POINT_FIELDS = ("displacement", "velocity", "contact_status", "normal_force", "tangential_force",
                "contact_pressure", "contact_shear", "reaction_force")


def compare(reader, f, name, found, values):
    """Compare a field read back with the expected values."""
    found = [float(x) for x in found]
    if len(found) != len(values):
        problems.append(f"{reader} {f}: {name} has {len(found)} values, expected {len(values)}")
        return
    scale = max([abs(v) for v in values] + [1e-300])
    worst = max(abs(a - b) for a, b in zip(found, values))
    if worst > 1e-12 * scale:
        problems.append(f"{reader} {f}: {name} differs by {worst:e} (scale {scale:e})")

if vtk is not None:
    # Everything VTK would print in ParaView's output window, captured.
    window = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(window)
    reader = vtk.vtkXMLUnstructuredGridReader()
    events = []
    for event in ("ErrorEvent", "WarningEvent"):
        reader.AddObserver(event, lambda obj, ev: events.append(ev))
    for f in files:
        path = os.path.join(directory, f)
        assert reader.CanReadFile(path), path
        reader.SetFileName(path)
        reader.Update()
        grid = reader.GetOutput()
        if grid.GetNumberOfPoints() != points or grid.GetNumberOfCells() != cells:
            problems.append(f"vtk {f}: {grid.GetNumberOfPoints()} points, {grid.GetNumberOfCells()} cells")
        for k in range(grid.GetNumberOfCells()):
            if grid.GetCellType(k) != vtk.VTK_QUAD:
                problems.append(f"vtk {f}: cell {k} is not a quad")
                break
        pd = grid.GetPointData()
        for name in POINT_FIELDS:
            if pd.GetArray(name) is None:
                problems.append(f"vtk {f}: no point array {name}")
        if pd.GetVectors() is None or pd.GetVectors().GetName() != "displacement":
            problems.append(f"vtk {f}: displacement is not the active vector")
        for name in ("sigma_xx", "sigma_yy", "sigma_xy", "von_mises", "body"):
            if grid.GetCellData().GetArray(name) is None:
                problems.append(f"vtk {f}: no cell array {name}")
        if expected is not None and f == files[-1]:
            for name, values in expected.items():
                array = pd.GetArray(name)
                if array is not None:
                    n = array.GetNumberOfTuples() * array.GetNumberOfComponents()
                    compare("vtk", f, name, [array.GetValue(i) for i in range(n)], values)
    text = window.GetOutput()
    if events or text.strip():
        problems.append(f"vtk: {events} {text}")
if meshio is not None:
    import warnings
    for f in files:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                mesh = meshio.read(os.path.join(directory, f))
            except Exception as e:
                problems.append(f"meshio {f}: {e}")
                continue
        if caught:
            problems.append(f"meshio {f}: " + "; ".join(str(w.message) for w in caught))
        if len(mesh.points) != points or sum(len(c.data) for c in mesh.cells) != cells:
            problems.append(f"meshio {f}: wrong size")
        if [c.type for c in mesh.cells] != ["quad"]:
            problems.append(f"meshio {f}: cells {[c.type for c in mesh.cells]}")
        for name in POINT_FIELDS:
            if name not in mesh.point_data:
                problems.append(f"meshio {f}: no point array {name}")
        if expected is not None and f == files[-1]:
            for name, values in expected.items():
                if name in mesh.point_data:
                    compare("meshio", f, name, mesh.point_data[name].reshape(-1), values)
if problems:
    print("\n".join(problems))
    sys.exit(1)
print("opened", len(files), "files with", " and ".join(readers))
if expected is not None:
    print("checked the fields", ", ".join(expected))
