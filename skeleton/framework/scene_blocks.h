// The contents of the three key blocks of a .ray file: camera { }, point_light { } and
// material = { }. Each reader checks every value where it is read (ranges, zero vectors,
// energy conservation), so the error points at the offending value.
#pragma once

#include "scene_description.h"
#include "scene_reader.h"

namespace caustic {

// keyword: the 'camera' or 'point_light' token just read; the block follows.
CameraDescription readCameraBlock(SceneReader& reader, const Token& keyword);
PointLightDescription readPointLightBlock(SceneReader& reader, const Token& keyword);

// materialKey: the 'material' key just read, with its '='; the block follows. Only
// squares may emit, so the shape kind is needed.
MaterialDescription readMaterialBlock(SceneReader& reader, const Token& materialKey, ShapeKind kind);

}  // namespace caustic
