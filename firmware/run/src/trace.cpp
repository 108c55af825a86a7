#include "trace.hpp"

#include <cstdio>

namespace bimanual::firmware {

void traceLine(double t, const SimBackend& b, const ControlLoop& loop) {
  const Vector3 p = b.objectPosition();
  const Vector6& wl = b.world->padContactWrench(0);
  const Vector6& wr = b.world->padContactWrench(1);
  const auto& out = loop.outputs();
  const SE3 XL = b.world->padContactPose(0), XR = b.world->padContactPose(1);
  const Matrix3 Rb = b.world->boxPose().R;
  const Vector3 eb = Rb.eulerAngles(2, 1, 0);
  const Vector3 eL = (Rb.transpose() * XL.R).eulerAngles(2, 1, 0);
  std::fprintf(stderr,
               "t=%.3f box (%.4f %.4f %.4f) padL (%.4f %.4f %.4f) padR (%.4f %.4f %.4f) "
               "FL (%.1f %.1f %.1f) FR (%.1f %.1f %.1f) nL %d nR %d adapted (%.4f %.4f %.4f)\n",
               t, p.x(), p.y(), p.z(), XL.p.x(), XL.p.y(), XL.p.z(), XR.p.x(), XR.p.y(), XR.p.z(),
               wl(3), wl(4), wl(5), wr(3), wr(4), wr(5), b.world->padContactCount(0),
               b.world->padContactCount(1), out.X_W_O_adapted.p.x(), out.X_W_O_adapted.p.y(),
               out.X_W_O_adapted.p.z());
  std::fprintf(stderr, "  box ypr (%.3f %.3f %.3f), pad L in box ypr (%.3f %.3f %.3f)\n", eb(0),
               eb(1), eb(2), eL(0), eL(1), eL(2));
  for (int i = 0; i < b.world->extraBoxCount(); ++i) {
    const SE3 X = b.world->extraBoxPose(i);
    const Vector3 e = X.R.eulerAngles(2, 1, 0);
    std::fprintf(stderr, "  stacked box %d (%.4f %.4f %.4f) ypr (%.3f %.3f %.3f)\n", i, X.p.x(),
                 X.p.y(), X.p.z(), e(0), e(1), e(2));
  }
}

}  // namespace bimanual::firmware
