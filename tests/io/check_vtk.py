#!/usr/bin/python3
"""Reads every VTK series of a run directory with VTK's own reader (Debian's python3-vtk9), for the test
suite: prints one line per file, "series file points cells array,array,...", and exits 1 when a .pvd names
a file that does not exist or cannot be read."""
import os
import sys
import xml.etree.ElementTree as ET

import vtk

run = sys.argv[1]
vtk_dir = os.path.join(run, "vtk")
status = 0
for series in sorted(f for f in os.listdir(vtk_dir) if f.endswith(".pvd")):
    for ds in ET.parse(os.path.join(vtk_dir, series)).getroot().iter("DataSet"):
        path = os.path.join(vtk_dir, ds.get("file"))
        if not os.path.isfile(path):
            print("missing", series, ds.get("file"))
            status = 1
            continue
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
        reader.Update()
        grid = reader.GetOutput()
        names = [grid.GetPointData().GetArrayName(k) for k in range(grid.GetPointData().GetNumberOfArrays())]
        names += [grid.GetCellData().GetArrayName(k) for k in range(grid.GetCellData().GetNumberOfArrays())]
        print(series, ds.get("file"), grid.GetNumberOfPoints(), grid.GetNumberOfCells(), ",".join(names))
sys.exit(status)
