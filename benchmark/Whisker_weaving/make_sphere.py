#!/usr/bin/python3
"""A Gmsh quad surface of the unit sphere (the corpus recipe: Frontal-Delaunay,
blossom recombination, RecombineAll, one subdivision step), for measurements
on larger surfaces than the corpus. Needs Debian's python3-gmsh.

usage: make_sphere.py MESH_SIZE OUT.msh   (0.1: 6.2k quads, 0.05: 24.6k quads)
"""
import gmsh, sys
gmsh.initialize(); gmsh.option.setNumber("General.Terminal",0)
gmsh.model.occ.addSphere(0,0,0,1.0); gmsh.model.occ.synchronize()
h=float(sys.argv[1])
gmsh.option.setNumber("Mesh.MeshSizeMin",h); gmsh.option.setNumber("Mesh.MeshSizeMax",h)
gmsh.option.setNumber("Mesh.Algorithm",6); gmsh.option.setNumber("Mesh.RecombinationAlgorithm",1)
gmsh.option.setNumber("Mesh.RecombineAll",1); gmsh.option.setNumber("Mesh.SubdivisionAlgorithm",1)
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion",4.1)
gmsh.write(sys.argv[2]); gmsh.finalize()
