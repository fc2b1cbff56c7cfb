#pragma once
/// \file
/// Which constraint bound a zoom decision (ZoomPlanner, eqs. (5) and (16)), alone, for the task's
/// per-frame record and whatever publishes it without the planner.

namespace activesense::zoom {

/// Which constraint decided a decision, the first that applies in this order.
enum class ZoomBound {
  none,        ///< eq. (5)'s optimum over the reachable candidates
  classifier,  ///< w_c of eq. (16) moved the choice
  visibility,  ///< the visibility floor (min_visibility) excluded a better candidate
  texture,     ///< a lens stands at its largest allowed focal length
  reach,       ///< a lens stands at the end of its reach this frame
};

inline const char* to_string(ZoomBound bound) {
  switch (bound) {
    case ZoomBound::none: return "none";
    case ZoomBound::classifier: return "classifier";
    case ZoomBound::visibility: return "visibility";
    case ZoomBound::texture: return "texture";
    case ZoomBound::reach: return "reach";
  }
  return "unknown";
}

}  // namespace activesense::zoom
