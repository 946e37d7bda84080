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
  // Written once here; the force loops, the neighbour list and the observables all use it.
  // Branch-free so that the pair loops vectorize: after the y shift |dx| < 1.5 L, so one x
  // shift always suffices. Shifting by 0 leaves a value unchanged, so the result is exactly
  // that of the branching form, and the image of (-dx, -dy) is exactly the negated image.
  MinimumImage minimumImage(double dx, double dy) const {
    const double shiftY = (dy > halfLength_ ? 1.0 : 0.0) - (dy < -halfLength_ ? 1.0 : 0.0);
    dy -= shiftY * length_;
    dx -= shiftY * wrappedOffset_;
    const double shiftX = (dx > halfLength_ ? 1.0 : 0.0) - (dx < -halfLength_ ? 1.0 : 0.0);
    dx -= shiftX * length_;
    return {dx, dy, static_cast<int>(shiftY)};
  }

 private:
  double length_ = 1.0;
  double halfLength_ = 0.5;
  double strain_ = 0.0;
  double wrappedOffset_ = 0.0;
};

}  // namespace rheoband::particle
