// lodlab: level-of-detail simplification with Ng & Wong's measures, their blend and QEM.
// The umbrella header: everything a program that links lodlab::core can use.
//
//   lodlab/mesh.h        meshes, the noise filter, InputError
//   lodlab/io.h          reading and writing OBJ, OFF, PLY (the format registry)
//   lodlab/measures.h    the measures, their readings and blends (MethodDescriptor)
//   lodlab/classify.h    vertex classes and the reach bound
//   lodlab/simplify.h    the collapse engine: simplify(), SimplifyOptions
//   lodlab/sequence.h    progressive sequences and their replay
//   lodlab/lodseq.h      the .lodseq file
//   lodlab/level_error.h measured error per level
//   lodlab/lod_select.h  automatic level selection by projected error
//   lodlab/metro.h       Metro's sampled surface distance
//   lodlab/closest_point.h, lodlab/parallel.h, lodlab/version.h
#pragma once

#include "lodlab/animation.h"
#include "lodlab/classify.h"
#include "lodlab/closest_point.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lod_select.h"
#include "lodlab/lodseq.h"
#include "lodlab/measures.h"
#include "lodlab/mesh.h"
#include "lodlab/normal_map.h"
#include "lodlab/metro.h"
#include "lodlab/parallel.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "lodlab/version.h"
