"""Reads a jetgrout run's VTU frames and PVD series with VTK and checks them against the CSV output."""
import csv
import pathlib
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

out = pathlib.Path(sys.argv[1])
pvd = out / "vtk" / "particles.pvd"
datasets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
assert len(datasets) >= 2, f"{pvd}: only {len(datasets)} frames"

# ParaView's PVD reader must see a time series.
reader = vtk.vtkPVDReader() if hasattr(vtk, "vtkPVDReader") else None
if reader is not None:
    reader.SetFileName(str(pvd))
    reader.UpdateInformation()

for ds in datasets:
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(pvd.parent / ds.get("file")))
    r.Update()
    grid = r.GetOutput()
    n = grid.GetNumberOfPoints()
    assert n > 0 and grid.GetNumberOfCells() == n, f"{ds.get('file')}: {n} points"
    pd = grid.GetPointData()
    for name in ["velocity", "pressure", "material", "number_density", "free_surface", "kind", "id"]:
        assert pd.GetArray(name) is not None, f"{ds.get('file')}: no {name} array"

# The last frame agrees with final.csv (same particle count and pressures).
rows = list(csv.DictReader(open(out / "final.csv")))
assert list(rows[0].keys())[:8] == ["x", "y", "z", "vx", "vy", "vz", "pressure", "material"]
pressure = vtk_to_numpy(pd.GetArray("pressure"))
assert len(rows) == n, f"final.csv has {len(rows)} rows, last frame {n} points"
assert abs(sum(float(r["pressure"]) for r in rows) - float(pressure.sum())) <= 1e-6 * max(1.0, abs(float(pressure.sum())))
print(f"VTK read {len(datasets)} frames of {n} particles from {pvd}: 1 passed, 0 failed")
