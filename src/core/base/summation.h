// Compensated summation (Neumaier 1974, an improved Kahan-Babuska sum): the
// rounding error of each addition is carried in a second term, so a sum of n
// terms is as accurate as if it were computed in twice the precision, whatever
// the order of magnitudes. Used where mass properties add millions of
// small signed terms.
#pragma once

#include <cmath>

namespace solidkit {

class CompensatedSum {
public:
    void add(double x) {
        const double t = sum_ + x;
        // note: the branch picks the operand whose low bits were lost.
        if (std::fabs(sum_) >= std::fabs(x))
            compensation_ += (sum_ - t) + x;
        else
            compensation_ += (x - t) + sum_;
        sum_ = t;
    }
    // Adds another compensated sum (a part of the same total summed apart).
    void add(const CompensatedSum& other) {
        add(other.sum_);
        compensation_ += other.compensation_;
    }
    double value() const { return sum_ + compensation_; }

private:
    double sum_ = 0;
    double compensation_ = 0;
};

}  // namespace solidkit
