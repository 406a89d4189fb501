#pragma once
// An input range over records decoded one at a time from a query, so a long session or map can be
// streamed without holding it in memory:  for (const CameraFrame& f : reader.frames()) { ... }

#include <functional>
#include <iterator>
#include <memory>
#include <optional>

namespace ffi::mapformat {

template <class Record>
class RecordRange {
 public:
  // Produces the next record, or nullopt when done.
  using Source = std::function<std::optional<Record>()>;
  explicit RecordRange(Source source) : source_(std::make_shared<Source>(std::move(source))) {}

  class iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = Record;
    using difference_type = std::ptrdiff_t;
    using pointer = const Record*;
    using reference = const Record&;

    iterator() = default;
    explicit iterator(std::shared_ptr<Source> source) : source_(std::move(source)) { advance(); }
    reference operator*() const { return *current_; }
    pointer operator->() const { return &*current_; }
    iterator& operator++() {
      advance();
      return *this;
    }
    void operator++(int) { advance(); }
    friend bool operator==(const iterator& a, const iterator& b) { return a.done() == b.done(); }
    friend bool operator!=(const iterator& a, const iterator& b) { return !(a == b); }  // C++17 readers (the ROS edge)

   private:
    bool done() const { return !current_.has_value(); }
    void advance() { current_ = source_ ? (*source_)() : std::nullopt; }
    std::shared_ptr<Source> source_;
    std::optional<Record> current_;
  };

  iterator begin() const { return iterator(source_); }
  iterator end() const { return iterator(); }

 private:
  std::shared_ptr<Source> source_;
};

}  // namespace ffi::mapformat
