#pragma once
// Hand-over of obstacle sets from a perception thread to a control thread:
// three values of T, one being written by the producer, one being read by
// the consumer, one in the middle holding the latest published value.
//
// Threading contract (one producer thread, one consumer thread):
//   - the producer fills back() (a PointCloud rebuilt in place, say) and
//     calls publish(): one atomic exchange, the filled value becomes the
//     latest and back() is then another value (the one the consumer gave up
//     last, or never used);
//   - the consumer calls acquire() at the start of each cycle: one atomic
//     load, and one exchange when something new was published; the value it
//     returns stays untouched by the producer until the consumer's next
//     acquire();
//   - neither side ever waits for the other, takes a lock or allocates;
//     values are reused, never freed, so a value's buffers reserved at setup
//     keep every later rebuild allocation-free;
//   - a value the producer publishes twice before the consumer acquires is
//     replaced: the consumer sees the latest value, not every value.
// Memory ordering: publish() releases the value's writes, acquire()
// acquires them, so everything the producer wrote before publish() is
// visible to the consumer after the acquire() that returns that value.

#include <array>
#include <atomic>
#include <cstdint>

namespace clearance {

template <class T>
class TripleBuffer {
 public:
  /// Three default-constructed values; acquire() returns one of them until
  /// the first publish().
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// Setup only (no thread running): each of the three values, to reserve
  /// their buffers. `i` in 0..2.
  T& value(int i) noexcept { return values_[static_cast<std::size_t>(i)]; }

  /// Producer: the value to fill before publish().
  T& back() noexcept { return values_[back_]; }
  /// Producer: makes back() the latest value. Wait-free.
  void publish() noexcept {
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  /// Consumer: the latest published value (or the one it already had when
  /// nothing new was published). Wait-free.
  const T& acquire() noexcept {
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndex;
    }
    return values_[front_];
  }
  /// Consumer: the value the last acquire() returned.
  const T& current() const noexcept { return values_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 3;
  static constexpr std::uint8_t kFresh = 4;
  std::array<T, 3> values_;
  // Each of 0, 1, 2 is held by exactly one of back_, middle_, front_.
  std::uint8_t back_ = 0;              // producer's
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t front_ = 2;             // consumer's
};

}  // namespace clearance
