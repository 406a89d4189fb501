#include "ffi/mapformat/session_store.hpp"
#include "schema.hpp"
#include "session_meta.hpp"
#include "value_codec.hpp"

namespace ffi::mapformat {

using detail::Database;
using detail::Statement;

struct SessionReader::Impl {
  explicit Impl(const std::filesystem::path& path)
      : db(std::make_shared<Database>(detail::openVerified(path, FileKind::Session, detail::OpenMode::ReadOnly))),
        info(detail::sessionInfoFromMeta(*db, detail::readMeta(*db))) {}

  // A range that runs `sql` and decodes each row with `decode`; the statement lives as long as the range.
  template <class Record, class Decode>
  RecordRange<Record> query(const char* sql, Decode decode) const {
    auto st = std::make_shared<Statement>(*db, sql);
    return RecordRange<Record>([db_keep = db, st, decode]() -> std::optional<Record> {
      if (!st->step()) return std::nullopt;
      st->setRowLabel("row id " + std::to_string(st->int64(0)));
      return decode(*st, *db_keep);
    });
  }

  std::shared_ptr<Database> db;
  SessionInfo info;
};

namespace {

CameraFrame decodeFrame(const Statement& st, const Database&) {
  CameraFrame f;
  f.id = st.int64(0);
  f.stamp_ns = st.int64(1);
  f.width = st.integer(2);
  f.height = st.integer(3);
  f.encoding = st.text(4);
  f.data = st.blob(5);
  return f;
}

constexpr const char* kFrameColumns = "SELECT id, stamp_ns, width, height, encoding, data FROM frames";

}  // namespace

SessionReader::SessionReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>(path)) {}
SessionReader::~SessionReader() = default;
SessionReader::SessionReader(SessionReader&&) noexcept = default;
SessionReader& SessionReader::operator=(SessionReader&&) noexcept = default;

const SessionInfo& SessionReader::info() const { return impl_->info; }
const std::filesystem::path& SessionReader::path() const { return impl_->db->path(); }

SessionCounts SessionReader::counts() const {
  Statement st(*impl_->db,
               "SELECT (SELECT count(*) FROM frames), (SELECT count(*) FROM scans), (SELECT count(*) FROM odometry), "
               "(SELECT count(*) FROM commands), (SELECT count(*) FROM ground_truth), (SELECT count(*) FROM events), "
               "(SELECT min(s) FROM (SELECT min(stamp_ns) AS s FROM frames UNION ALL SELECT min(stamp_ns) FROM scans "
               "UNION ALL SELECT min(stamp_ns) FROM odometry)), "
               "(SELECT max(s) FROM (SELECT max(stamp_ns) AS s FROM frames UNION ALL SELECT max(stamp_ns) FROM scans "
               "UNION ALL SELECT max(stamp_ns) FROM odometry))");
  st.step();
  SessionCounts c;
  c.frames = st.int64(0);
  c.scans = st.int64(1);
  c.odometry = st.int64(2);
  c.commands = st.int64(3);
  c.ground_truth = st.int64(4);
  c.events = st.int64(5);
  c.first_stamp_ns = st.isNull(6) ? 0 : st.int64(6);
  c.last_stamp_ns = st.isNull(7) ? 0 : st.int64(7);
  return c;
}

RecordRange<CameraFrame> SessionReader::frames() const {
  static const std::string sql = std::string(kFrameColumns) + " ORDER BY stamp_ns, id";
  return impl_->query<CameraFrame>(sql.c_str(), decodeFrame);
}

std::optional<CameraFrame> SessionReader::frame(std::int64_t id) const {
  static const std::string sql = std::string(kFrameColumns) + " WHERE id = ?";
  Statement st(*impl_->db, sql);
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  st.setRowLabel("row id " + std::to_string(id));
  return decodeFrame(st, *impl_->db);
}

RecordRange<LaserScan> SessionReader::scans() const {
  return impl_->query<LaserScan>(
      "SELECT id, stamp_ns, angle_min, angle_increment, range_min, range_max, beam_count, ranges FROM scans "
      "ORDER BY stamp_ns, id",
      [](const Statement& st, const Database& db) {
        LaserScan s;
        s.id = st.int64(0);
        s.stamp_ns = st.int64(1);
        s.angle_min = st.real(2);
        s.angle_increment = st.real(3);
        s.range_min = st.real(4);
        s.range_max = st.real(5);
        const auto beams = st.int64(6);
        s.ranges = detail::blobToFloats(db, st.blob(7), static_cast<std::size_t>(std::max<std::int64_t>(beams, 0)),
                                        "scans.ranges of row id " + std::to_string(s.id));
        return s;
      });
}

RecordRange<OdometrySample> SessionReader::odometry() const {
  return impl_->query<OdometrySample>(
      "SELECT id, stamp_ns, x, y, theta, v, omega FROM odometry ORDER BY stamp_ns, id",
      [](const Statement& st, const Database&) {
        return OdometrySample{st.int64(0), st.int64(1), st.real(2), st.real(3), st.real(4), st.real(5), st.real(6)};
      });
}

RecordRange<VelocityCommand> SessionReader::commands() const {
  return impl_->query<VelocityCommand>(
      "SELECT id, stamp_ns, v, omega, source FROM commands ORDER BY stamp_ns, id",
      [](const Statement& st, const Database&) {
        return VelocityCommand{st.int64(0), st.int64(1), st.real(2), st.real(3), st.text(4)};
      });
}

RecordRange<GroundTruthPose> SessionReader::groundTruth() const {
  return impl_->query<GroundTruthPose>(
      "SELECT id, stamp_ns, x, y, theta FROM ground_truth ORDER BY stamp_ns, id",
      [](const Statement& st, const Database&) {
        return GroundTruthPose{st.int64(0), st.int64(1), st.real(2), st.real(3), st.real(4)};
      });
}

RecordRange<SessionEvent> SessionReader::events() const {
  return impl_->query<SessionEvent>(
      "SELECT id, stamp_ns, level, kind, message FROM events ORDER BY stamp_ns, id",
      [](const Statement& st, const Database& db) {
        return SessionEvent{st.int64(0), st.int64(1), detail::eventLevelFromString(db, st.text(2)), st.text(3),
                            st.text(4)};
      });
}

}  // namespace ffi::mapformat
