#pragma once
// The wsr topics' samples as JSON, for `wsr request --json`, `wsr echo` and `wsr status --json`.

#include <nlohmann/json.hpp>

#include "wsr/dds/conversions.hpp"

namespace wsr::cli {

nlohmann::json MessageJson(const wsr_msgs::msg::Bearing& b);
nlohmann::json MessageJson(const wsr_msgs::msg::BearingRequest& r);
nlohmann::json MessageJson(const wsr_msgs::msg::ServiceStatus& s);  // without uptime_s (see StatusJson)
nlohmann::json MessageJson(const wsr_msgs::msg::Localization& l);
nlohmann::json MessageJson(const wsr_msgs::msg::AoaProfile& p);  // the grid's size, not its values
nlohmann::json MessageJson(const wsr_msgs::msg::CsiFrame& f);    // the payload's size, not its bytes
nlohmann::json MessageJson(const wsr_msgs::msg::LinkWindow& w);  // counts, not the arrays
nlohmann::json MessageJson(const geometry_msgs::msg::PoseStamped& p);
nlohmann::json MessageJson(const geometry_msgs::msg::PoseWithCovarianceStamped& p);

// A service's status as `wsr status --json` lists it (MessageJson and its uptime).
nlohmann::json StatusJson(const wsr_msgs::msg::ServiceStatus& s);

}  // namespace wsr::cli
