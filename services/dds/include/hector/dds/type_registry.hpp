#pragma once
// The printer registry of the generated v1 topic types (fastdds-notes #9: no dynamic types; every
// hector type is ours). `hector topic echo` finds the type name of a topic from discovery and
// looks it up here.
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace hector::dds {

/// JSON with the keys in IDL field order.
using OrderedJson = nlohmann::ordered_json;

/// One registered topic type.
struct TopicType {
  std::string type_name;  // the DDS type name, e.g. "hector::v1::NodeStatus"
  /// A fresh TypeSupport of the generated PubSubType (create_data()/delete_data() give samples).
  std::function<eprosima::fastdds::dds::TypeSupport()> make_type_support;
  /// Sample (a pointer to the generated type, as from TypeSupport::create_data()) → JSON.
  /// Nested structs are objects, sequences arrays, enums their enumerator name (an unknown wire
  /// value prints as "unknown(<n>)"), octet sequences a lowercase hex string, NaN/inf null.
  std::function<OrderedJson(const void* sample)> to_json;
};

/// Every topic type of idl/hector/*.idl, sorted by type name.
const std::vector<TopicType>& TopicTypes();

/// The entry for `type_name`, or nullptr when it is not a registered topic type.
const TopicType* FindTopicType(std::string_view type_name);

/// The value at a dotted path (`points.0.status.code`: object keys, array indices), or nullptr.
const OrderedJson* FindField(const OrderedJson& value, std::string_view path);

/// Checks `path` against a type's default sample: every object key up to the first array index
/// must exist. Returns an empty string when valid, else a message naming the missing component
/// and the keys available there.
std::string CheckFieldPath(const TopicType& type, std::string_view path);

/// The CDR bytes of a sample (a pointer from `type.create_data()`), with the 4-byte encapsulation
/// header: what goes on the wire and into a record file. Throws std::runtime_error naming the type
/// when the type support refuses.
std::vector<std::uint8_t> Serialize(eprosima::fastdds::dds::TypeSupport& type, void* sample);

/// Fills `sample` from CDR bytes made by Serialize; throws std::runtime_error naming the type and
/// the byte count when they do not decode as that type.
void Deserialize(eprosima::fastdds::dds::TypeSupport& type, const std::vector<std::uint8_t>& bytes,
                 void* sample);

/// Default of `hector topic echo`: arrays longer than this print their first elements only.
inline constexpr std::size_t kEchoMaxArrayElements = 8;

/// A copy of `value` in which every array (at any depth) longer than `max_elements` keeps its
/// first `max_elements` elements followed by one string element `marker(n)`, n = the elements
/// left out. The result stays valid JSON.
OrderedJson TruncateArrays(const OrderedJson& value, std::size_t max_elements,
                           const std::function<std::string(std::size_t)>& marker);

}  // namespace hector::dds
