// One person's potential intent (features + head-pose / posture SVC scores +
// fusion) in the default mode, `n` times: the loop whose instructions
// count.sh counts under qemu. Usage: intent_frame MODELS.txt N vector|portable
// (MODELS.txt from dump_default_models.py). Prints the fused score, so that
// the instruction sets can be seen to agree.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hri_intent/intent.hpp"
#include "hri_intent/rotation.hpp"

using namespace hri_intent;

static SvcClassifier read_svc(std::istream& in, VectorIsa isa) {
  int nc, nsv, d, npair;
  SvcParams p;
  in >> nc >> nsv >> d >> npair >> p.gamma;
  p.classes.resize(nc);
  p.n_support.resize(nc);
  for (int& v : p.classes) in >> v;
  for (int& v : p.n_support) in >> v;
  p.support_vectors.resize(nsv, d);
  for (Eigen::Index i = 0; i < p.support_vectors.size(); ++i) in >> p.support_vectors.data()[i];
  p.dual_coef.resize(nc - 1, nsv);
  for (Eigen::Index i = 0; i < p.dual_coef.size(); ++i) in >> p.dual_coef.data()[i];
  for (auto* v : {&p.intercept, &p.prob_a, &p.prob_b}) {
    v->resize(npair);
    for (double& x : *v) in >> x;
  }
  if (!in) throw std::runtime_error("models file: truncated");
  return SvcClassifier(std::move(p), isa);
}

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: intent_frame MODELS.txt N vector|portable\n");
    return 2;
  }
  const long n = std::atol(argv[2]);
  const VectorIsa isa = std::string(argv[3]) == "portable" ? VectorIsa::Portable : VectorIsa::Avx512;
  std::ifstream in(argv[1]);
  double gaze_m, threshold, wg, wp, wh, eye_max, min_conf;
  int use_eye;
  in >> gaze_m >> threshold >> wg >> wp >> wh >> eye_max >> min_conf >> use_eye;
  SvcClassifier head = read_svc(in, isa), posture = read_svc(in, isa);
  IntentModel im{head,
                 HeadRepresentation::FaceDirection,
                 Alignment::LookAt,
                 posture,
                 PostureFeature::ShoulderWidthRatio,
                 gaze_m,
                 use_eye != 0,
                 eye_max,
                 min_conf,
                 FusionConfig{wg, wp, wh, threshold, MissingPolicy::Renormalize}};
  im.validate();
  // The person of benchmarks/bench_intent.py: head 1 m away, slightly turned;
  // neck, shoulders and mid-hip seen (pixels, confidence 0.9).
  FaceObservation face;
  face.head_position_m = Vec3(0.04, -0.08, 1.0);
  face.head_rotation = openface_rotation(0.05, -0.1, 0.02);
  face.eyes_valid = false;
  std::vector<double> joints(3 * body25::kNumJoints, 0.0);
  const int seen[4][3] = {{body25::kNeck, 320, 200},
                          {body25::kRShoulder, 235, 200},
                          {body25::kLShoulder, 405, 200},
                          {body25::kMidHip, 320, 350}};
  for (const auto& j : seen) {
    joints[3 * j[0]] = j[1];
    joints[3 * j[0] + 1] = j[2];
    joints[3 * j[0] + 2] = 0.9;
  }
  volatile double sink = 0;
  for (long i = 0; i < n; ++i) sink = sink + score_features(im, extract_features(im, &face, joints.data())).fused;
  const IntentScores s = score_features(im, extract_features(im, &face, joints.data()));
  std::printf("kernels %s, fused %.17g\n", isa_name(head.kernel_isa()), s.fused);
  return 0;
}
