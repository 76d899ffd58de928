#!/usr/bin/env python3
"""A smooth height-field grid with normals and texture coordinates, as an OBJ: the attribute
build's cost figures in docs/attributes.md use it.  Usage: grid.py N OUT.obj (2 (N-1)^2
triangles: N = 317 gives 200k, N = 708 gives 1.0 M)."""
import sys, math
n=int(sys.argv[1]); out=open(sys.argv[2],'w')
w=out.write
for j in range(n):
    for i in range(n):
        x=i/(n-1); y=j/(n-1); z=0.05*math.sin(6*x)*math.cos(5*y)
        w("v %.6f %.6f %.6f\n"%(x,y,z))
for j in range(n):
    for i in range(n):
        x=i/(n-1); y=j/(n-1)
        w("vt %.6f %.6f\n"%(x,y))
for j in range(n):
    for i in range(n):
        x=i/(n-1); y=j/(n-1)
        dx=0.05*6*math.cos(6*x)*math.cos(5*y); dy=-0.05*5*math.sin(6*x)*math.sin(5*y)
        l=math.sqrt(dx*dx+dy*dy+1); w("vn %.6f %.6f %.6f\n"%(-dx/l,-dy/l,1/l))
for j in range(n-1):
    for i in range(n-1):
        a=j*n+i+1; b=a+1; c=a+n; d=c+1
        w("f %d/%d/%d %d/%d/%d %d/%d/%d\n"%(a,a,a,b,b,b,d,d,d))
        w("f %d/%d/%d %d/%d/%d %d/%d/%d\n"%(a,a,a,d,d,d,c,c,c))
