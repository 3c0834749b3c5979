#include "testing/walking_scene.h"

#include <cmath>

#include "conetrack/core/data_path.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "testing/testing.h"

namespace conetrack::testing {

namespace {

cv::Mat Background(int width, int height, bool* real) {
  const std::filesystem::path video = DataDir() / "video" / "vtest.avi";
  cv::Mat frame;
  *real = false;
  if (std::filesystem::exists(video)) {
    io::VideoSource source(video, io::VideoSourceOptions{});
    *real = source.Read(&frame);
  }
  return synth::FitBackground(frame, width, height);
}

}  // namespace

WalkingScene MakeWalkingScene(int num_frames, int width, int height) {
  WalkingScene scene;
  const std::filesystem::path model_path = SourceDir() / "models" / "body" / "sidenbladh.yaml";
  scene.render_model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(model_path));
  scene.model = std::make_shared<const body::BodyModel>(scene.render_model->WithoutOptionalParts());
  const synth::WalkingGait gait(scene.render_model, synth::WalkingOptions{});
  const std::vector<body::BodyPose> render_poses = gait.Sequence(30.0, num_frames);
  synth::SequenceCameraOptions camera_options;
  camera_options.width = width;
  camera_options.height = height;
  camera_options.azimuth_rad = -M_PI / 3;  // -60 degrees, as `conetrack synth` by default
  scene.camera = synth::CameraForSequence(render_poses, camera_options);
  const cv::Mat background = Background(width, height, &scene.real_background);
  synth::RenderOptions render;
  render.noise_sigma = 2.0;
  const synth::Appearance appearance = synth::Appearance::Default(*scene.render_model);
  for (int i = 0; i < num_frames; ++i) {
    const auto world_from_part = body::ForwardKinematics(render_poses[i]);
    scene.frames.push_back(synth::Render(scene.camera, *scene.render_model, world_from_part,
                                         background, appearance, render, 1000 + i)
                               .image);
    scene.poses.emplace_back(scene.model, render_poses[i].values());
    scene.joints.push_back(body::JointPositions(render_poses[i]));
  }
  return scene;
}

}  // namespace conetrack::testing
