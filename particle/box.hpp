#pragma once
// The square periodic cell with Lees-Edwards boundaries (shear along x, gradient along y).
// The image of the cell one period up (y + L) is shifted in x by the offset strain * L and moves
// with the velocity jump rate * L. The strain is stored unwrapped; the minimum image uses the
// offset wrapped into [-L/2, L/2), which is the tilt of the equivalent triclinic cell.

namespace rheoband::particle {

struct MinimumImage {
  double dx;
  double dy;
  int imageY;  // +1: the nearest image of j is the one a period up (y_j + L), -1: down, 0: same
};

class LeesEdwardsBox {
 public:
  LeesEdwardsBox() = default;
  explicit LeesEdwardsBox(double length) : length_(length), halfLength_(0.5 * length) {}

  double length() const { return length_; }
  double area() const { return length_ * length_; }
  double strain() const { return strain_; }
  double offset() const { return strain_ * length_; }  // unwrapped image shift
  double wrappedOffset() const { return wrappedOffset_; }

  void setStrain(double strain) {
    strain_ = strain;
    const double o = strain * length_;
    wrappedOffset_ = o - length_ * static_cast<double>(static_cast<long long>(o / length_ + 0.5));
    if (wrappedOffset_ >= halfLength_) wrappedOffset_ -= length_;
    if (wrappedOffset_ < -halfLength_) wrappedOffset_ += length_;
  }

  // Separation r_i - r_j between nearest images, for positions inside the cell [0, L)^2.
  // Written once here; the force loop, the neighbour list and the observables all use it.
  MinimumImage minimumImage(double dx, double dy) const {
    int imageY = 0;
    if (dy > halfLength_) {
      dy -= length_;
      dx -= wrappedOffset_;
      imageY = 1;
    } else if (dy < -halfLength_) {
      dy += length_;
      dx += wrappedOffset_;
      imageY = -1;
    }
    // |dx| < 1.5 L here, so at most two shifts; branches beat floor() in the pair loop.
    if (dx > halfLength_) {
      dx -= length_;
      if (dx > halfLength_) dx -= length_;
    } else if (dx < -halfLength_) {
      dx += length_;
      if (dx < -halfLength_) dx += length_;
    }
    return {dx, dy, imageY};
  }

 private:
  double length_ = 1.0;
  double halfLength_ = 0.5;
  double strain_ = 0.0;
  double wrappedOffset_ = 0.0;
};

}  // namespace rheoband::particle
