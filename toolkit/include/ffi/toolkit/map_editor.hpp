#pragma once
// ffi-map edit and stitch: changes to a map's keyframe graph. Every operation is one transaction (all
// of it lands, or none of it, even when the process is killed), appends a row to the edit history, and
// recomputes the feature flow of the temporal edges it creates, from the stored features.

#include <optional>
#include <string>
#include <vector>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/vision/flow_estimator.hpp"

namespace ffi::toolkit {

class EditError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EditConfig {
  vision::FlowEstimatorConfig estimator;  // how edge flows are recomputed
  int min_junction_inliers = 40;          // merge / stitch: verified matches a junction needs
  int junction_window = 5;                // stitch: keyframes at the start of the next segment to try
  int redundant_min_inliers = 150;        // prune --redundant: neighbours must still match this well...
  double redundant_max_flow_px = 20.0;    // ...and this little apart
};

struct EditSummary {
  std::string description;  // for people: what was done
  int keyframes_removed = 0;
  int edges_recomputed = 0;
};

class MapEditor {
 public:
  MapEditor(mapformat::MapStore& map, EditConfig config = {});

  // Removes keyframes by id; the temporal chain is rejoined around them. Refuses unknown ids and edits
  // that would leave a segment empty.
  EditSummary prune(const std::vector<std::int64_t>& keyframe_ids);
  // Removes keyframes whose neighbours match each other well enough (see EditConfig).
  EditSummary pruneRedundant(const std::string& segment);
  // Keyframes from `at_seq` on become a new segment `new_name`.
  EditSummary split(const std::string& segment, int at_seq, const std::string& new_name);
  // Appends segment `second` to `first` (junction verified by matching), removing `second`.
  EditSummary merge(const std::string& first, const std::string& second);
  // Removes `head` keyframes from the start and `tail` from the end.
  EditSummary trim(const std::string& segment, int head, int tail);
  EditSummary rename(const std::string& segment, const std::string& new_name);
  // A route through `segments` in order; each junction is found by matching the end of one segment
  // against the first keyframes of the next, and stored as a junction edge.
  EditSummary stitch(const std::string& route, const std::vector<std::string>& segments);

  // f(to | from) and its counts from the stored features.
  vision::PairFlow flowBetween(std::int64_t from_keyframe, std::int64_t to_keyframe) const;

 private:
  mapformat::Segment requireSegment(const std::string& name) const;
  void rejoin(std::int64_t segment_id, EditSummary& summary);  // missing temporal edges between neighbours
  void record(const std::string& command, const std::string& parameters_json);

  mapformat::MapStore& map_;
  EditConfig config_;
  vision::FlowEstimator estimator_;
};

}  // namespace ffi::toolkit
