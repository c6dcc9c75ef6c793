#pragma once
// A measured material named in a scene or material file ("preset": "skin1"), shared by the
// scene reader (scene_file.h) and the S(wi)SS material reader (swiss_file.h).

#include "core/json_locate.h"
#include "core/materials.h"

namespace sssval::scene {

/// \brief The row of core/materials.h named by the string at `key`.
/// \throw JsonInputError "NAME:LINE: key 'PATH': ..." for a missing or non-string value or an
///        unknown name (the message lists the valid ones)
const MeasuredMaterial& PresetAt(const JsonDocument& doc, const JsonPointer& key);

}  // namespace sssval::scene
