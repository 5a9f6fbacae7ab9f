#pragma once
/// \file
/// RingBuffer<T>: a double-ended queue in one contiguous block, for the control thread's
/// queues (the estimator's history, the virtual CAN bus's frames). std::deque allocates and
/// frees a node every few elements as it slides (every element, for the estimator's ~500-byte
/// steps); a RingBuffer allocates only when it grows past its largest size so far, so a queue
/// whose length stays bounded stops allocating after its first fill. Header-only, depends on
/// nothing (it lives beside the clock, which the same users share).
///
///   RingBuffer<int> q;
///   q.push_back(1); q.push_back(2); q.pop_front();   // q.front() == 2, q[0] == 2
///   auto it = std::lower_bound(q.begin(), q.end(), 2);  // random-access iterators

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <stdexcept>
#include <utility>
#include <vector>

namespace anguilla {

template <typename T>
class RingBuffer {
 public:
  template <bool Const>
  class Iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = T;
    using difference_type = std::ptrdiff_t;
    using pointer = std::conditional_t<Const, const T*, T*>;
    using reference = std::conditional_t<Const, const T&, T&>;
    using Owner = std::conditional_t<Const, const RingBuffer, RingBuffer>;

    Iterator() = default;
    Iterator(Owner* owner, std::size_t i) : owner_(owner), i_(i) {}
    operator Iterator<true>() const  // NOLINT: implicit, like std iterators
        requires(!Const) {
      return {owner_, i_};
    }

    reference operator*() const { return (*owner_)[i_]; }
    pointer operator->() const { return &(*owner_)[i_]; }
    reference operator[](difference_type n) const { return (*owner_)[i_ + n]; }
    Iterator& operator++() { return ++i_, *this; }
    Iterator& operator--() { return --i_, *this; }
    Iterator operator++(int) { return {owner_, i_++}; }
    Iterator operator--(int) { return {owner_, i_--}; }
    Iterator& operator+=(difference_type n) { return i_ += n, *this; }
    Iterator& operator-=(difference_type n) { return i_ -= n, *this; }
    friend Iterator operator+(Iterator a, difference_type n) { return a += n; }
    friend Iterator operator+(difference_type n, Iterator a) { return a += n; }
    friend Iterator operator-(Iterator a, difference_type n) { return a -= n; }
    friend difference_type operator-(const Iterator& a, const Iterator& b) {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const Iterator& a, const Iterator& b) { return a.i_ == b.i_; }
    friend auto operator<=>(const Iterator& a, const Iterator& b) { return a.i_ <=> b.i_; }

   private:
    Owner* owner_ = nullptr;
    std::size_t i_ = 0;  ///< position from the front
  };
  using iterator = Iterator<false>;
  using const_iterator = Iterator<true>;
  using value_type = T;

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return slots_.size(); }

  T& operator[](std::size_t i) { return slots_[wrap(head_ + i)]; }
  const T& operator[](std::size_t i) const { return slots_[wrap(head_ + i)]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  iterator begin() { return {this, 0}; }
  iterator end() { return {this, size_}; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size_}; }

  /// Appends (by assignment into a slot kept from earlier use: a value type whose storage is
  /// inline, or whose vectors keep their capacity, allocates nothing here either).
  void push_back(T value) {
    if (size_ == slots_.size()) grow();
    slots_[wrap(head_ + size_)] = std::move(value);
    ++size_;
  }
  void pop_front() {
    if (size_ == 0) throw std::logic_error("RingBuffer::pop_front on an empty buffer");
    head_ = wrap(head_ + 1);
    --size_;
  }
  /// Inserts before `pos` (elements after it move back by one).
  iterator insert(const_iterator pos, T value) {
    const auto at = static_cast<std::size_t>(pos - const_iterator(begin()));
    push_back(std::move(value));
    for (std::size_t i = size_ - 1; i > at; --i) std::swap((*this)[i], (*this)[i - 1]);
    return {this, at};
  }
  void clear() { head_ = size_ = 0; }
  /// Room for at least n elements without growing (growing moves every element into a new
  /// block: a millisecond for the estimator's 2 s history, so it reserves it up front).
  void reserve(std::size_t n) {
    if (n > slots_.size()) grow(n);
  }

 private:
  std::size_t wrap(std::size_t i) const { return i < slots_.size() ? i : i - slots_.size(); }
  void grow(std::size_t at_least = 0) {
    std::vector<T> bigger(std::max(at_least, slots_.empty() ? std::size_t{16} : 2 * slots_.size()));
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = std::move((*this)[i]);
    slots_ = std::move(bigger);
    head_ = 0;
  }

  std::vector<T> slots_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace anguilla
