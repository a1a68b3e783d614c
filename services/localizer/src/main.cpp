// wsr-localizer: this robot's position from its accepted bearings and the neighbours' known positions.
#include "localizer_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  return wsr::service::RunService(argc, argv, "localizer", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::localizer::LocalizerApp>(context);
  });
}
