#pragma once
// The view state of a Scene as text: what a snapshot stores into the case,
// what the kiosk persists to resume after a crash, and what a session
// recording starts from. Geometry and default focus are the case's and are
// not stored; numbers are written with 17 digits so that a restore gives
// back the same doubles and a replay the same frames.
//
//   volfocus-view 1
//   case phantom-full
//   camera perspective <target xyz> <orientation wxyz> <viewHeightMm> <fovY> <sceneRadiusMm>
//   focus <centre xyz mm> <half size xyz mm>
//   mapping <none|bifocal|fisheye|lens> <magnification> <distortion> <lensTransition>
//   attenuation <off|distance|viewpoint> <1|2|3> <power> <regionFraction>
//   highlight <0|1> <1|2|3> <restrictToFocus 0|1> <r g b>
//   colour <centre> <width>
//   opacity <centre> <width>
//   render <shaded|composite|mip>     (composite: unshaded, "as is")
//   preset <name>                     (a built-in preset; absent: none, the grey ramps)
//   outside-body <hidden|shown>       (absent: hidden)
//   crop <min xyz> <max xyz>
//   slices <centre xyz LPS> <locked 0|1> <3 view heights> <3 x pan xy>
//   layout <active pane 0..3> <maximised pane 0..3 or -1>
//   measurements <count> <count x from xyz LPS, to xyz LPS>   (absent: none)
//   measurement-kinds <count x distance|dome|neck>            (absent: all distances)

#include "core/Result.h"
#include "kiosk/ui/Scene.h"

#include <string>
#include <string_view>

namespace volfocus::ui {

std::string viewStateText(const Scene& scene);

// Applies a stored view state to `scene` (which holds the case's geometry).
// Refuses, naming `source` and the line, anything malformed, out of range
// or stored for another case; on error `scene` is unchanged.
Result<void> applyViewState(Scene& scene, std::string_view text, std::string_view source);

// A measurement's distance as the screen shows it: "12.4 mm" (a dome or a
// neck width: "dome 5.0 mm"), with ", true mm" while a mapping distorts the
// view (the distance is the patient's, whatever the picture's scale).
std::string distanceText(const Scene& scene, const Measurement& measurement);

// Same view: equal texts.
bool sameView(const Scene& a, const Scene& b);

}  // namespace volfocus::ui
