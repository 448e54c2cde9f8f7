#pragma once
// --status FILE: after every frame, what the kiosk shows, for tests to read
// without looking at pixels.
//
//   frame <n>
//   state <state>
//   mode <mode>
//   cases <count>                                          (the case tiles, in order)
//   tile-<i> <id> [broken] [resampled] [warnings <count>]
//   selected <i> <id>                                      (the highlighted case)
//   tiles-on-screen <first> <count>
//   selected-warning <sentence>                            (one line per warning of the highlighted case)
//   focus-on-screen-<pane> <centre x y> <half size x y>   (Explore, Playback; window pixels)
//   measurement <mm> <from xyz> <to xyz> <kind>            (one per measurement, LPS mm, distance|dome|neck|height;
//                                                          the last wins in a map)
//   dome-neck <dome> <neck> <ratio> <lowest> <highest> <class>  (after each neck read against its dome)
//   aspect-ratio <height> <neck> <ratio> <lowest> <highest>     (each dome height read against its neck)
//   focus-cursor <x y>                                     (Focus here mode: the cursor, window pixels)
//   measure-cursor <pane> <x y>                            (Measure, Dome/neck modes; window pixels)
//   measure-start <xyz>                                    (Measure, Dome/neck modes: the first point placed)
//   measure-refused <sentence>                             (why the last point was refused)
//   volfocus-view 1 ...                                    (Explore, Playback; kiosk/ui/SceneText.h)

#include "kiosk/ui/UiMachine.h"

#include <string>

namespace volfocus::kiosk {

std::string statusText(long frame, const ui::UiMachine& machine);

}  // namespace volfocus::kiosk
