# Writes ${OUT}: each shader in ${DIR} as a C++ raw string constant (mesh.vert -> kMeshVert).
set(content "// generated from shaders/ by cmake/embed_shaders.cmake; do not edit\n#pragma once\n")
foreach(pair "mesh.vert;kMeshVert" "mesh.frag;kMeshFrag")
  list(GET pair 0 file)
  list(GET pair 1 name)
  file(READ ${DIR}/${file} text)
  string(APPEND content "static const char* const ${name} = R\"lodlab_glsl(${text})lodlab_glsl\";\n")
endforeach()
file(WRITE ${OUT} "${content}")
