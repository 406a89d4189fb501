#pragma once
// The raw-session store: written by ffi-teach while recording, read by ffi-map build and the replay driver.
//
// Crash safety: the file is in WAL mode and the writer commits at least every `commit_interval` (default
// 0.25 s, from a background thread as well as on every add), so a killed recorder loses at most that
// much and leaves a file that opens and passes `PRAGMA integrity_check`. Readers can open the file while
// the writer is still appending; they see everything committed so far.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "ffi/mapformat/record_range.hpp"
#include "ffi/mapformat/session_records.hpp"

namespace ffi::mapformat {

struct SessionWriterOptions {
  // Longest time an added record stays uncommitted (seconds of wall time).
  std::chrono::milliseconds commit_interval{250};
  // Replace an existing file at the path instead of refusing to overwrite it.
  bool overwrite = false;
};

class SessionWriter {
 public:
  // Creates a new session file. Refuses to overwrite an existing file unless options.overwrite.
  SessionWriter(const std::filesystem::path& path, SessionInfo info, SessionWriterOptions options = {});
  ~SessionWriter();  // commits what is pending
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  // Each add returns the new record's id. Non-finite numbers are refused (InvalidArgument).
  std::int64_t addFrame(const CameraFrame& frame);
  std::int64_t addScan(const LaserScan& scan);  // NaN ranges are allowed: they mean "no return"
  std::int64_t addOdometry(const OdometrySample& odometry);
  std::int64_t addCommand(const VelocityCommand& command);
  std::int64_t addGroundTruth(const GroundTruthPose& pose);
  std::int64_t addEvent(const SessionEvent& event);

  // Commits everything added so far.
  void flush();
  const std::filesystem::path& path() const;
  const SessionInfo& info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct SessionCounts {
  std::int64_t frames = 0, scans = 0, odometry = 0, commands = 0, ground_truth = 0, events = 0;
  Nanoseconds first_stamp_ns = 0, last_stamp_ns = 0;  // over all frames, scans and odometry
};

class SessionReader {
 public:
  explicit SessionReader(const std::filesystem::path& path);
  ~SessionReader();
  SessionReader(SessionReader&&) noexcept;
  SessionReader& operator=(SessionReader&&) noexcept;

  const SessionInfo& info() const;
  const std::filesystem::path& path() const;
  SessionCounts counts() const;

  // Streams in stamp order (ties in insertion order), one record in memory at a time.
  RecordRange<CameraFrame> frames() const;
  RecordRange<LaserScan> scans() const;
  RecordRange<OdometrySample> odometry() const;
  RecordRange<VelocityCommand> commands() const;
  RecordRange<GroundTruthPose> groundTruth() const;
  RecordRange<SessionEvent> events() const;

  std::optional<CameraFrame> frame(std::int64_t id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::mapformat
