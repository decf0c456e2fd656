// `mogra synth --preview`: a contact sheet PNG of a synthesised scene (issue 13). A few moments
// (evenly spaced from the first frame to the last, or chosen), each seen from half court (above
// and behind the play) and from the sideline (at eye height), both framed on the play: every player
// as its body capsules (scene_bodies.h, the same FK of the same motions that scene.glb holds), the
// ball (ball_track.h, the same track as scene.glb's ball node), the court lines, the basket,
// players' ids. Rendered by the software renderer in raster.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "synth/synthesis.h"

namespace mogra {

// The contact sheet's name in a synthesis output directory (`mogra synth --preview`); the
// directory check counts it among synth's own files.
inline constexpr char kContactSheetFileName[] = "contact_sheet.png";

struct ContactSheetOptions {
  uint32_t moments = 6;          // evenly spaced, when `frames` is empty
  std::vector<uint32_t> frames;  // the moments to show, scene frames
  uint32_t columns = 3;          // moments per row (each row: the court view over the side view)
  int panel_width = 480, panel_height = 360;
  std::string subtitle;  // under the title, e.g. "seed 1, 2 chains"
};

// The frames a contact sheet shows (evenly spaced, first and last included).
std::vector<uint32_t> ContactSheetFrames(uint32_t scene_frames, uint32_t moments);

// The PNG file's bytes.
Result<std::string> RenderContactSheet(const SynthesisOutcome& outcome,
                                       const ContactSheetOptions& options = {});

// RenderContactSheet written atomically to `path`.
Status WriteContactSheet(const std::string& path, const SynthesisOutcome& outcome,
                         const ContactSheetOptions& options = {});

}  // namespace mogra
