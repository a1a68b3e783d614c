// wsr-pose-provider: publishes this robot's antenna pose on rt/wsr/<robot>/pose.
#include "pose_provider_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  return wsr::service::RunService(argc, argv, "pose-provider", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::pose_provider::PoseProviderApp>(context);
  });
}
