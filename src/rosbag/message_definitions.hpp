#pragma once
// Private: md5 sums and full definition texts of the ROS 1 message types liotrack writes (the
// connection headers of a bag need both; readers such as python3-rosbag and Foxglove rebuild the
// message classes from the text). Generated from Debian's genpy messages, see the .cpp.

#include <string_view>
#include <vector>

namespace liotrack::rosbag_detail {

struct MessageDefinition {
  std::string_view type;        ///< "sensor_msgs/PointCloud2"
  std::string_view md5sum;
  std::string_view definition;  ///< the full text with its dependencies (genpy's _full_text)
};

const std::vector<MessageDefinition>& message_definitions();

/// The entry of `type`; throws std::invalid_argument for a type liotrack does not write.
const MessageDefinition& message_definition(std::string_view type);

}  // namespace liotrack::rosbag_detail
