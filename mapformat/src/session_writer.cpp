#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <thread>

#include "ffi/mapformat/session_store.hpp"
#include "ffi/version.hpp"
#include "schema.hpp"
#include "session_meta.hpp"
#include "value_codec.hpp"

namespace ffi::mapformat {

using detail::Database;
using detail::Statement;

struct SessionWriter::Impl {
  Impl(const std::filesystem::path& path, SessionInfo session_info, SessionWriterOptions opts)
      : db(prepareFile(path, opts), detail::OpenMode::Create), info(std::move(session_info)), options(opts) {
    db.exec("PRAGMA journal_mode = WAL");
    db.exec("PRAGMA synchronous = NORMAL");
    info.software_version = kSoftwareVersion;
    info.schema_version = kSessionSchemaVersion;
    if (info.session_id.empty()) info.session_id = detail::randomHexId();
    if (info.created_utc.empty()) info.created_utc = detail::utcNow();
    {
      detail::Transaction tx(db);
      detail::createSchema(db, detail::sessionSchema());
      detail::writeMeta(db, detail::sessionInfoToMeta(info));
      tx.commit();
    }
    frame = std::make_unique<Statement>(db, "INSERT INTO frames (stamp_ns, width, height, encoding, data) VALUES (?, ?, ?, ?, ?)");
    scan = std::make_unique<Statement>(db, "INSERT INTO scans (stamp_ns, angle_min, angle_increment, range_min, range_max, beam_count, ranges) VALUES (?, ?, ?, ?, ?, ?, ?)");
    odometry = std::make_unique<Statement>(db, "INSERT INTO odometry (stamp_ns, x, y, theta, v, omega) VALUES (?, ?, ?, ?, ?, ?)");
    command = std::make_unique<Statement>(db, "INSERT INTO commands (stamp_ns, v, omega, source) VALUES (?, ?, ?, ?)");
    ground_truth = std::make_unique<Statement>(db, "INSERT INTO ground_truth (stamp_ns, x, y, theta) VALUES (?, ?, ?, ?)");
    event = std::make_unique<Statement>(db, "INSERT INTO events (stamp_ns, level, kind, message) VALUES (?, ?, ?, ?)");
    flusher = std::jthread([this](std::stop_token stop) { flushLoop(stop); });
  }

  // While recording the file is in WAL mode (appends that survive SIGKILL); a finished recording is left
  // in rollback mode, as a finished map is (map_store.cpp): its readers (`ffi-map build`, `inspect`) then
  // leave no -wal/-shm files beside it. Not possible while another connection has it open: it then stays
  // WAL, which readers handle too.
  ~Impl() {
    flusher.request_stop();
    wake.notify_all();
    if (flusher.joinable()) flusher.join();
    try {
      std::lock_guard lock(mutex);
      commitLocked();
    } catch (...) {
      // Destructors must not throw; what was committed before stays in the file.
    }
    for (auto* st : {&frame, &scan, &odometry, &command, &ground_truth, &event}) st->reset();
    if (db.handle()) {
      sqlite3_busy_timeout(db.handle(), 0);
      sqlite3_exec(db.handle(), "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
    }
  }

  static const std::filesystem::path& prepareFile(const std::filesystem::path& path, const SessionWriterOptions& opts) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
      if (!opts.overwrite) {
        throw MapFormatError(ErrorKind::InvalidArgument, path, "already exists; refusing to overwrite a recording",
                             "choose another output path, or pass the overwrite option");
      }
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix, ec);
    }
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    return path;
  }

  // Runs `insert` inside the open write transaction, committing when the interval has passed.
  template <class Bind>
  std::int64_t add(Statement& st, Bind&& bind) {
    std::lock_guard lock(mutex);
    if (!in_transaction) {
      db.exec("BEGIN IMMEDIATE");
      in_transaction = true;
      opened_at = std::chrono::steady_clock::now();
    }
    bind(st);
    st.run();
    const std::int64_t id = db.lastInsertId();
    if (std::chrono::steady_clock::now() - opened_at >= options.commit_interval) commitLocked();
    return id;
  }

  void commitLocked() {
    if (!in_transaction) return;
    db.exec("COMMIT");
    in_transaction = false;
  }

  void flushLoop(std::stop_token stop) {
    std::unique_lock lock(mutex);
    while (!stop.stop_requested()) {
      wake.wait_for(lock, stop, options.commit_interval / 2, [] { return false; });
      if (stop.stop_requested()) break;
      if (in_transaction && std::chrono::steady_clock::now() - opened_at >= options.commit_interval) {
        try {
          commitLocked();
        } catch (...) {
          // The next add or flush reports the failure to the caller.
        }
      }
    }
  }

  Database db;
  SessionInfo info;
  SessionWriterOptions options;
  std::unique_ptr<Statement> frame, scan, odometry, command, ground_truth, event;
  std::mutex mutex;
  std::condition_variable_any wake;
  bool in_transaction = false;
  std::chrono::steady_clock::time_point opened_at;
  std::jthread flusher;  // last member: started after, stopped before everything it uses
};

SessionWriter::SessionWriter(const std::filesystem::path& path, SessionInfo info, SessionWriterOptions options)
    : impl_(std::make_unique<Impl>(path, std::move(info), options)) {}

SessionWriter::~SessionWriter() = default;

std::int64_t SessionWriter::addFrame(const CameraFrame& f) {
  if (f.width <= 0 || f.height <= 0 || f.data.empty()) {
    throw MapFormatError(ErrorKind::InvalidArgument, path(),
                         "refusing to store an empty camera frame (" + std::to_string(f.width) + "x" +
                             std::to_string(f.height) + ", " + std::to_string(f.data.size()) + " bytes)",
                         "the camera delivered no image; check the driver");
  }
  return impl_->add(*impl_->frame, [&](Statement& st) {
    st.bind(1, f.stamp_ns).bind(2, f.width).bind(3, f.height).bind(4, f.encoding).bind(5, std::span(f.data));
  });
}

std::int64_t SessionWriter::addScan(const LaserScan& s) {
  return impl_->add(*impl_->scan, [&](Statement& st) {
    st.bind(1, s.stamp_ns).bind(2, s.angle_min).bind(3, s.angle_increment).bind(4, s.range_min).bind(5, s.range_max);
    st.bind(6, static_cast<std::int64_t>(s.ranges.size())).bind(7, detail::floatsToBlob(s.ranges));
  });
}

std::int64_t SessionWriter::addOdometry(const OdometrySample& o) {
  return impl_->add(*impl_->odometry, [&](Statement& st) {
    st.bind(1, o.stamp_ns).bind(2, o.x).bind(3, o.y).bind(4, o.theta).bind(5, o.v).bind(6, o.omega);
  });
}

std::int64_t SessionWriter::addCommand(const VelocityCommand& c) {
  return impl_->add(*impl_->command, [&](Statement& st) {
    st.bind(1, c.stamp_ns).bind(2, c.v).bind(3, c.omega).bind(4, c.source);
  });
}

std::int64_t SessionWriter::addGroundTruth(const GroundTruthPose& p) {
  return impl_->add(*impl_->ground_truth, [&](Statement& st) {
    st.bind(1, p.stamp_ns).bind(2, p.x).bind(3, p.y).bind(4, p.theta);
  });
}

std::int64_t SessionWriter::addEvent(const SessionEvent& e) {
  return impl_->add(*impl_->event, [&](Statement& st) {
    st.bind(1, e.stamp_ns).bind(2, detail::toString(e.level)).bind(3, e.kind).bind(4, e.message);
  });
}

void SessionWriter::flush() {
  std::lock_guard lock(impl_->mutex);
  impl_->commitLocked();
}

const std::filesystem::path& SessionWriter::path() const { return impl_->db.path(); }
const SessionInfo& SessionWriter::info() const { return impl_->info; }

}  // namespace ffi::mapformat
