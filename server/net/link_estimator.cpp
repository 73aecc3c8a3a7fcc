#include "net/link_estimator.hpp"

#include <algorithm>

namespace litstream::net {

namespace {

using stream::Tier;
using Seconds = std::chrono::duration<double>;

// What a tier's frame weighs against the full one's, until one of it is seen (640x480, q80).
constexpr std::array<double, stream::kTierCount> kTypicalShare{1.0, 0.55, 0.3};
// A window counts when it had this many frames offered (a paused room offers few).
constexpr int kFramesForAVerdict = 3;
// Under: fewer frames sent than this share of those offered, with some superseded.
constexpr double kKeepsUp = 0.9;
// A tier fits a rate when its frames need at most this share of it (the rest is headroom).
constexpr double kFits = 0.9;
// The link is what holds it back when its writes took at least this share of the window.
constexpr double kBusy = 0.8;

Tier tier_at(std::size_t i) { return static_cast<Tier>(i); }

}  // namespace

LinkEstimator::LinkEstimator(Clock::time_point start)
    : window_start_(start), retry_at_(start), cap_free_at_(start) {}

void LinkEstimator::offered(bool superseded,
                            const std::array<std::size_t, stream::kTierCount>& bytes,
                            Clock::time_point now) {
  for (std::size_t i = 0; i < bytes.size(); ++i)
    if (bytes[i] > 0) frame_bytes_[i] = static_cast<double>(bytes[i]);
  ++offered_;
  if (superseded) ++superseded_;
  if (now - window_start_ >= kWindow) end_window(now);
}

void LinkEstimator::writing(Clock::time_point now) { write_since_ = now; }

void LinkEstimator::count_busy(Clock::time_point now) {
  if (write_since_) busy_ += now - std::max(*write_since_, window_start_);
}

void LinkEstimator::sent(std::size_t bytes, Clock::time_point now) {
  ++sent_;
  sent_bytes_ += static_cast<double>(bytes);
  count_busy(now);
  write_since_.reset();
  if (cap_)
    cap_free_at_ = std::max(cap_free_at_, now) + std::chrono::duration_cast<Clock::duration>(
                                                     Seconds(static_cast<double>(bytes) / *cap_));
  if (now - window_start_ >= kWindow) end_window(now);
}

void LinkEstimator::set_cap(std::optional<double> bytes_per_second, Clock::time_point now) {
  cap_ = bytes_per_second;
  cap_free_at_ = now;
  step_to(capped(tier_), now);
}

double LinkEstimator::frame_bytes(Tier t) const {
  const auto i = static_cast<std::size_t>(t);
  if (frame_bytes_[i] > 0) return frame_bytes_[i];
  for (std::size_t k = 0; k < frame_bytes_.size(); ++k)
    if (frame_bytes_[k] > 0) return frame_bytes_[k] * kTypicalShare[i] / kTypicalShare[k];
  return 0.0;
}

Tier LinkEstimator::fitting(double bytes_per_second, double fps) const {
  for (std::size_t i = 0; i < stream::kTierCount; ++i)
    if (frame_bytes(tier_at(i)) * fps <= kFits * bytes_per_second) return tier_at(i);
  return Tier::Small;
}

Tier LinkEstimator::capped(Tier t) const {
  if (!cap_ || offered_fps_ <= 0.0) return t;
  return stream::lighter_of(t, fitting(*cap_, offered_fps_));
}

void LinkEstimator::step_to(Tier tier, Clock::time_point now) {
  if (tier == tier_) return;
  if (tier < tier_) stepped_up_at_ = now;
  tier_ = tier;
  ++changes_;
  headroom_since_.reset();
}

void LinkEstimator::end_window(Clock::time_point now) {
  const double seconds = Seconds(now - window_start_).count();
  const int offered = offered_, sent = sent_, superseded = superseded_;
  const double drained = sent_bytes_ / seconds;
  count_busy(now);  // a write still on counts up to now; the next window counts the rest
  const double busy = Seconds(busy_).count() / seconds;
  window_start_ = now;
  offered_ = sent_ = superseded_ = 0;
  sent_bytes_ = 0.0;
  busy_ = {};
  if (offered < kFramesForAVerdict) return;  // too few frames to tell anything
  offered_fps_ = offered / seconds;
  step_to(capped(tier_), now);  // the cap, now that the rate is known
  if (superseded > 0 && sent < kKeepsUp * offered && busy >= kBusy) {
    headroom_since_.reset();
    if (!short_before_) {  // one window: a stall, or the start of a slow link
      short_before_ = drained;
      return;
    }
    // Two in a row, it cannot keep up: the more it drained in them is what its link carries.
    carried_ = std::max(drained, *short_before_);
    short_before_.reset();
    // A step up that fails soon waits twice as long before the next try.
    const bool failed_try = stepped_up_at_ && now - *stepped_up_at_ < kStepUpAfter * 2;
    retry_after_ = failed_try ? std::min<Clock::duration>(retry_after_ * 2, kLongestRetry)
                              : Clock::duration(kFirstRetry);
    retry_at_ = now + retry_after_;
    stepped_up_at_.reset();
    const Tier lower =
        stream::lighter_of(fitting(*carried_, offered_fps_),
                           tier_ == Tier::Small ? Tier::Small
                                                : tier_at(static_cast<std::size_t>(tier_) + 1));
    step_to(capped(lower), now);
    return;
  }
  short_before_.reset();
  if (!headroom_since_) headroom_since_ = now;
  if (tier_ == Tier::Full || now - *headroom_since_ < kStepUpAfter) return;
  const Tier up = tier_at(static_cast<std::size_t>(tier_) - 1);
  const bool fits = carried_ && frame_bytes(up) * offered_fps_ <= kFits * *carried_;
  if ((fits || now >= retry_at_) && capped(up) == up) step_to(up, now);
}

Tier LinkEstimator::still_tier() const {
  const double full = frame_bytes(Tier::Full);
  const auto carries = [full](const std::optional<double>& rate) {
    return !rate || *rate * 0.5 >= full;
  };
  return carries(carried_) && carries(cap_) ? Tier::Full : tier_;
}

LinkEstimator::Clock::duration LinkEstimator::cap_wait(Clock::time_point now) const {
  return cap_ && cap_free_at_ > now ? cap_free_at_ - now : Clock::duration::zero();
}

}  // namespace litstream::net
