#include "activesense/ros/bag_replay.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <streambuf>
#include <system_error>
#include <vector>

#include <boost/make_shared.hpp>
#include <bzlib.h>

#include <rosbag/bag.h>
#include <roslz4/lz4s.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include "activesense/core/error.hpp"
#include "activesense/ros/conversions.hpp"
#include "activesense/ros/joint_motion.hpp"

namespace activesense::ros {

namespace {

constexpr const char* image_type = "sensor_msgs/Image";
constexpr const char* compressed_type = "sensor_msgs/CompressedImage";
constexpr const char* camera_info_type = "sensor_msgs/CameraInfo";
constexpr const char* joint_state_type = "sensor_msgs/JointState";

// A message's stamp: its header's, or the bag's time when the header has none.
template <typename Message>
core::Stamp stamp_of(const Message& message, const rosbag::MessageInstance& instance) {
  return message.header.stamp.isZero() ? to_stamp(instance.getTime()) : to_stamp(message.header.stamp);
}

// The little-endian uint32 at `bytes` (a bag's lengths and offsets, ROS serialization's).
std::uint32_t u32_at(const void* bytes) {
  const auto* b = static_cast<const unsigned char*>(bytes);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

// A little-endian uint32 at the stream's position; false at the end.
bool read_u32(std::istream& in, std::uint32_t& value) {
  char b[4];
  if (!in.read(b, 4)) return false;
  value = u32_at(b);
  return true;
}

// The fields <field_len><name>=<value> of a record's header, or of a connection record's data
// (the connection header), by name; why they are malformed in `problem`.
std::map<std::string, std::string> header_fields(const std::string& header, std::string& problem) {
  std::map<std::string, std::string> fields;
  for (std::size_t at = 0; at < header.size();) {
    if (header.size() - at < 4) {
      problem = "has a field cut short";
      return fields;
    }
    const std::uint32_t length = u32_at(header.data() + at);
    if (length > header.size() - at - 4) {
      problem = "has a field longer than its header";
      return fields;
    }
    const std::string text = header.substr(at + 4, length);
    const std::size_t equals = text.find('=');
    if (equals == std::string::npos) {
      problem = "has a header field without '='";
      return fields;
    }
    fields[text.substr(0, equals)] = text.substr(equals + 1);
    at += 4 + length;
  }
  return fields;
}

// A little-endian uint64 field of a record's header (index_pos, chunk_pos), if it has one.
std::optional<std::uint64_t> u64_field(const std::map<std::string, std::string>& fields, const std::string& name) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 8) return std::nullopt;
  std::uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = value << 8 | std::uint64_t(static_cast<unsigned char>(it->second[std::size_t(i)]));
  return value;
}

// The most a compressed chunk may declare it decompresses to: rosbag closes a chunk once it
// holds 768 KB (its default), so a chunk is that and one message; the check holds one
// decompressed chunk at a time, and a small file of such chunks costs time, not memory.
constexpr std::uint32_t max_chunk_bytes = 64u << 20;

// Why the lz4 stream of a chunk (roslz4's frame: magic, descriptor, blocks <size><data> whose
// size's top bit marks a stored block, an end mark 0 and a checksum) is malformed, or "".
// roslz4 copies a block into a buffer of the descriptor's block size without comparing the two
// (a heap overflow for a larger block), so every block is checked against it before roslz4 runs;
// `most` is then the most the stream can decompress to (an lz4 byte stands for at most 255).
std::string check_lz4_frame(const std::string& data, std::uint64_t& most) {
  if (data.size() < 7 || u32_at(data.data()) != 0x184D2204u) return "is not an lz4 stream";
  const int block_id = (static_cast<unsigned char>(data[5]) >> 4) & 7;
  if (block_id < 4) return "declares an lz4 block size other than 64 KB, 256 KB, 1 MB or 4 MB";
  const std::uint32_t block_bytes = 1u << (8 + 2 * block_id);
  most = 0;
  for (std::size_t at = 7;;) {
    if (data.size() - at < 4) return "has an lz4 stream cut short";
    const std::uint32_t word = u32_at(data.data() + at);
    at += 4;
    if ((word & 0x7FFFFFFFu) == 0) {  // the end mark, as roslz4 reads it (the stored bit masked off)
      if (data.size() - at != 4) return "has an lz4 stream that does not end with its checksum";
      return "";
    }
    const std::uint32_t size = word & 0x7FFFFFFFu;
    if (size > block_bytes) {
      return "has an lz4 block of " + std::to_string(size) + " bytes, more than its stream's blocks of " +
             std::to_string(block_bytes);
    }
    if (size > data.size() - at) return "has an lz4 block longer than its stream";
    most += (word >> 31) ? size : 255 * std::uint64_t(size);
    at += size;
  }
}

// A chunk's data decompressed (bz2 or lz4) to the `size` its header declares, or why it cannot
// be: a stream that is malformed, or decompresses to more or less. The output grows with what
// the stream gives, so that a small file that declares a large chunk allocates little. `data`
// is the decompressors' input (they take non-const pointers) and is left as it was.
std::string decompressed_chunk(const std::string& compression, std::string& data, std::uint32_t size,
                               std::string& out) {
  if (size > max_chunk_bytes) {
    return "declares a chunk of " + std::to_string(size) + " bytes, more than " + std::to_string(max_chunk_bytes);
  }
  const std::string whole = "does not decompress to the " + std::to_string(size) + " bytes it declares";
  if (compression == "lz4") {
    std::uint64_t most = 0;
    const std::string problem = check_lz4_frame(data, most);
    if (!problem.empty()) return problem;
    if (size > most) return whole;
    out.assign(size, '\0');
    unsigned int produced = size;
    if (roslz4_buffToBuffDecompress(data.data(), unsigned(data.size()), out.data(), &produced) != ROSLZ4_OK ||
        produced != size) {
      return whole;
    }
    return "";
  }
  if (compression != "bz2") return "has an unknown compression '" + compression + "'";
  struct Bz2Stream {
    bz_stream stream{};
    bool started = BZ2_bzDecompressInit(&stream, 0, 0) == BZ_OK;
    ~Bz2Stream() {
      if (started) BZ2_bzDecompressEnd(&stream);
    }
  } bz2;
  if (!bz2.started) return "could not start a bz2 decompression";
  bz_stream& stream = bz2.stream;
  stream.next_in = data.data();
  stream.avail_in = unsigned(data.size());
  out.assign(std::min<std::uint32_t>(size, 1u << 20), '\0');
  std::size_t produced = 0;
  std::string problem;
  for (;;) {
    stream.next_out = out.data() + produced;
    stream.avail_out = unsigned(out.size() - produced);
    const int result = BZ2_bzDecompress(&stream);
    produced = out.size() - stream.avail_out;
    if (result == BZ_STREAM_END) break;
    if (result != BZ_OK) {
      problem = "is not a whole bz2 stream";
      break;
    }
    if (stream.avail_out == 0) {
      if (out.size() == size) {
        problem = whole;
        break;
      }
      out.resize(std::min<std::size_t>(size, 2 * out.size()));
    } else if (stream.avail_in == 0) {
      problem = "has a bz2 stream cut short";
      break;
    }
  }
  if (problem.empty() && produced != size) problem = whole;
  return problem;
}

// A stream over bytes held elsewhere (a decompressed chunk, read in place), seekable.
class BytesBuffer final : public std::streambuf {
 public:
  explicit BytesBuffer(std::string& bytes) { setg(bytes.data(), bytes.data(), bytes.data() + bytes.size()); }

 protected:
  pos_type seekoff(off_type offset, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    char* base = dir == std::ios_base::beg ? eback() : dir == std::ios_base::cur ? gptr() : egptr();
    if (offset < eback() - base || offset > egptr() - base) return pos_type(off_type(-1));
    setg(eback(), base + offset, egptr());
    return pos_type(off_type(gptr() - eback()));
  }
  pos_type seekpos(pos_type position, std::ios_base::openmode which) override {
    return seekoff(off_type(position), std::ios_base::beg, which);
  }
};

// A ROS bag 2.0 is "#ROSBAG V2.0\n" and records <header_len><header><data_len><data>, a header
// being fields <field_len><name>=<value>. librosbag trusts these lengths: it reads past a
// header's end and allocates what a length declares (4 GB for a 15-byte file). Every record of
// [begin, end), and of a chunk's data (decompressed: bz2, lz4), is checked to lie within its
// parent, with its header's fields, and a connection record's connection header, within it; the
// positions librosbag seeks to (the file header's index_pos, a chunk info's chunk_pos) must be
// records checked so, and the chunk offsets an index record gives its messages at must be
// message records of the chunk (librosbag reads a connection record there as a message's
// header and its connection header as the message's fields: past its buffer). Every record
// has an op; a chunk holds messages and connections only. `starts` gets, in order, the
// positions librosbag may read a record at: every record's at the top, a chunk's messages' in
// a chunk. Returns why the file is malformed, or "" when all is whole.
std::string check_bag_records(std::istream& in, std::uint64_t begin, std::uint64_t end, bool top,
                              std::vector<std::uint64_t>& starts, std::vector<std::uint64_t>& seeks) {
  std::uint64_t at = begin;
  std::optional<std::vector<std::uint64_t>> chunk_messages;  // the last chunk's message offsets in its data
  while (at < end) {
    const std::string where = "the record at byte " + std::to_string(at);
    std::uint32_t header_length = 0, data_length = 0;
    in.seekg(std::streamoff(at));
    if (end - at < 4 || !read_u32(in, header_length)) return where + " is cut short";
    if (header_length > end - at - 4) return where + " declares a header longer than its file or chunk";
    std::string header(header_length, '\0');
    if (!in.read(header.data(), std::streamsize(header_length))) return where + " is cut short";
    std::string problem;
    const auto fields = header_fields(header, problem);
    if (!problem.empty()) return where + " " + problem;
    const auto field = [&](const char* name) {
      const auto it = fields.find(name);
      return it == fields.end() ? std::string() : it->second;
    };
    if (field("op").size() != 1) return where + " has no one-byte op";
    const char op = field("op")[0];
    if (!top && op != '\x02' && op != '\x07') return where + " is neither a message nor a connection, in a chunk";
    if (top || op == '\x02') starts.push_back(at);
    for (const char* position : {"index_pos", "chunk_pos"}) {
      if (const auto p = u64_field(fields, position)) seeks.push_back(*p);
    }
    at += 4 + std::uint64_t(header_length);
    if (end - at < 4 || !read_u32(in, data_length)) return where + " is cut short before its data";
    if (data_length > end - at - 4) return where + " declares data longer than its file or chunk";
    // The record's data, read where it is checked (a connection's, an index's).
    const auto read_data = [&](std::string& data) {
      data.assign(data_length, '\0');
      return bool(in.read(data.data(), std::streamsize(data_length)));
    };
    std::string data;
    if (op == '\x07') {  // a connection: its data is the connection header
      if (!read_data(data)) return where + " is cut short";
      header_fields(data, problem);
      if (!problem.empty()) return where + ": its connection header " + problem;
    }
    if (top && op == '\x04') {  // the index of the chunk before: (sec, nsec, offset) each
      if (data_length % 12 != 0) return where + " is an index whose data is not whole entries";
      if (!read_data(data)) return where + " is cut short";
      for (std::size_t entry = 0; entry < data.size(); entry += 12) {
        const std::uint32_t offset = u32_at(data.data() + entry + 8);
        if (chunk_messages && !std::binary_search(chunk_messages->begin(), chunk_messages->end(), offset)) {
          return where + " indexes a message at chunk offset " + std::to_string(offset) + ", where no message begins";
        }
      }
    }
    if (top && op == '\x05') {
      const std::string compression = field("compression");
      std::vector<std::uint64_t> messages;  // positions in the file, or in the decompressed data
      chunk_messages.emplace();
      if (compression == "none") {
        const std::string why = check_bag_records(in, at + 4, at + 4 + data_length, false, messages, seeks);
        if (!why.empty()) return why;
        for (const std::uint64_t position : messages) chunk_messages->push_back(position - (at + 4));
      } else {
        const std::string chunk = "the " + compression + " chunk at byte " + std::to_string(at - 4 - header_length);
        const auto size = fields.find("size");
        if (size == fields.end() || size->second.size() != 4) return chunk + " has no 4-byte size";
        std::string decompressed;
        if (!read_data(data)) return chunk + " is cut short";
        const std::string why_not = decompressed_chunk(compression, data, u32_at(size->second.data()), decompressed);
        if (!why_not.empty()) return chunk + " " + why_not;
        BytesBuffer bytes(decompressed);
        std::istream records(&bytes);
        const std::string why = check_bag_records(records, 0, decompressed.size(), false, messages, seeks);
        if (!why.empty()) return "in " + chunk + " (bytes counted in its decompressed data), " + why;
        *chunk_messages = std::move(messages);
      }
    }
    at += 4 + std::uint64_t(data_length);
  }
  return "";
}

// One field of a message's serialized layout (ROS 1 serialization: little-endian, a string or
// a variable-length array prefixed by its uint32 length).
struct Field {
  enum Kind { fixed, string, array, string_array } kind;
  std::uint32_t bytes = 0;  ///< fixed: the field's size; array: one element's
};
constexpr Field fixed(std::uint32_t bytes) { return {Field::fixed, bytes}; }
constexpr Field string_field{Field::string, 0};
constexpr Field array_of(std::uint32_t element_bytes) { return {Field::array, element_bytes}; }
constexpr Field string_array{Field::string_array, 0};
// Why a serialized message does not fit `layout` (a length declaring more bytes than the
// message has, or the message shorter than its fields), or "". ros::serialization resizes a
// vector to its declared length before it finds the message too short: a length of 2^31 would
// zero-fill 2 GB first.
std::string check_layout(const std::vector<std::uint8_t>& data, const std::vector<Field>& layout) {
  std::size_t at = 0;
  const auto remaining = [&] { return data.size() - at; };
  const auto length = [&](std::uint32_t& n) {
    if (remaining() < 4) return false;
    n = u32_at(data.data() + at);
    at += 4;
    return true;
  };
  int index = 0;
  for (const Field& field : layout) {
    const std::string where = "field " + std::to_string(index++);
    std::uint32_t n = 0;
    switch (field.kind) {
      case Field::fixed:
        if (remaining() < field.bytes) return where + " is cut short";
        at += field.bytes;
        break;
      case Field::string:
      case Field::array: {
        if (!length(n)) return where + "'s length is cut short";
        const std::uint64_t bytes = std::uint64_t(n) * (field.kind == Field::string ? 1 : field.bytes);
        if (bytes > remaining()) {
          return where + " declares " + std::to_string(n) + " elements, more than the message's " +
                 std::to_string(remaining()) + " remaining bytes";
        }
        at += std::size_t(bytes);
        break;
      }
      case Field::string_array:
        if (!length(n)) return where + "'s length is cut short";
        if (std::uint64_t(n) * 4 > remaining()) {
          return where + " declares " + std::to_string(n) + " strings, more than the message's " +
                 std::to_string(remaining()) + " remaining bytes hold";
        }
        for (std::uint32_t i = 0; i < n; ++i) {
          std::uint32_t characters = 0;
          if (!length(characters) || characters > remaining()) return where + " has a string longer than the message";
          at += characters;
        }
        break;
    }
  }
  return "";
}

// The layouts of the messages the bag devices read; each begins with std_msgs/Header (seq and
// stamp: 12 bytes, frame_id).
template <typename Message>
const std::vector<Field>& layout_of();
template <>
const std::vector<Field>& layout_of<sensor_msgs::Image>() {
  // height, width; encoding; is_bigendian, step; data
  static const std::vector<Field> layout{fixed(12), string_field, fixed(8), string_field, fixed(5), array_of(1)};
  return layout;
}
template <>
const std::vector<Field>& layout_of<sensor_msgs::CompressedImage>() {
  static const std::vector<Field> layout{fixed(12), string_field, string_field, array_of(1)};  // format; data
  return layout;
}
template <>
const std::vector<Field>& layout_of<sensor_msgs::CameraInfo>() {
  // height, width; distortion_model; D; K, R, P; binning_x, binning_y; roi (4 uint32, do_rectify)
  static const std::vector<Field> layout{fixed(12),   string_field,  fixed(8), string_field,
                                         array_of(8), fixed(30 * 8), fixed(8), fixed(17)};
  return layout;
}
template <>
const std::vector<Field>& layout_of<sensor_msgs::JointState>() {
  // name; position, velocity, effort
  static const std::vector<Field> layout{fixed(12), string_field, string_array, array_of(8), array_of(8), array_of(8)};
  return layout;
}

// A bag's message decoded after its declared lengths are checked against its size (a
// core::InvalidArgument naming the field otherwise), instead of MessageInstance::instantiate,
// which trusts them. Empty for a message of another type.
template <typename Message>
boost::shared_ptr<Message> decoded(const rosbag::MessageInstance& m) {
  if (!m.isType<Message>()) return nullptr;
  std::vector<std::uint8_t> data(m.size());
  ::ros::serialization::OStream out(data.data(), std::uint32_t(data.size()));
  m.write(out);
  const std::string problem = check_layout(data, layout_of<Message>());
  if (!problem.empty()) {
    throw core::InvalidArgument(std::string("malformed ") + ::ros::message_traits::datatype<Message>() +
                                " message on " + m.getTopic() + ": " + problem);
  }
  auto message = boost::make_shared<Message>();
  ::ros::serialization::IStream in(data.data(), std::uint32_t(data.size()));
  ::ros::serialization::deserialize(in, *message);
  return message;
}

}  // namespace

class BagReader::Impl {
 public:
  rosbag::Bag bag;
};

BagReader::BagReader(const std::filesystem::path& file) : file_(file), impl_(std::make_unique<Impl>()) {
  std::error_code io;
  if (!std::filesystem::is_regular_file(file, io)) throw core::ParseError(file.string(), 0, "no such bag file");
  {
    std::ifstream in(file, std::ios::binary);
    const std::string magic = "#ROSBAG V2.0\n";
    std::string start(magic.size(), '\0');
    // librosbag takes any first line of the form "#ROS<text> V<major>.<minor>" and reads the
    // records after it (fuzz_bag found "#ROSBA\xff\xff\xff\x04#ROSBAG V2.0" read past a heap
    // buffer): format 2.0 with its exact first line, or nothing.
    if (!in.read(start.data(), std::streamsize(start.size())) || start != magic) {
      throw core::ParseError(file.string(), 0, "not a readable ROS 1 bag: its first line is not '#ROSBAG V2.0'");
    }
    const std::uint64_t file_size = std::filesystem::file_size(file, io);
    std::vector<std::uint64_t> starts, seeks;
    std::string reason;
    try {
      reason = check_bag_records(in, magic.size(), file_size, true, starts, seeks);
    } catch (const std::bad_alloc&) {
      reason = "it needs more memory to check than this machine gives";
    }
    for (const std::uint64_t position : seeks) {
      // A position at the file's end is an empty index (a bag without messages).
      if (reason.empty() && !std::binary_search(starts.begin(), starts.end(), position) && position != file_size) {
        reason = "a record points at byte " + std::to_string(position) + ", where no record begins";
      }
    }
    if (!reason.empty()) throw core::ParseError(file.string(), 0, "not a readable ROS 1 bag: " + reason);
  }
  try {
    impl_->bag.open(file.string(), rosbag::bagmode::Read);
    rosbag::View view(impl_->bag);
    for (const rosbag::ConnectionInfo* connection : view.getConnections()) {
      std::string name;
      try {
        name = global_topic(connection->topic);
      } catch (const core::InvalidArgument&) {
        throw core::ParseError(file.string(), 0, "a connection names no topic ('" + connection->topic + "')");
      }
      TopicInfo& info = topics_[name];
      if (!info.type.empty() && info.type != connection->datatype) {
        throw core::ParseError(file.string(), 0, "topic " + name + " carries both " + info.type + " and " +
                                                     connection->datatype);
      }
      info.type = connection->datatype;
      names_in_bag_[name] = connection->topic;
    }
    for (auto& [name, info] : topics_) {
      info.messages = rosbag::View(impl_->bag, rosbag::TopicQuery(names_in_bag_.at(name))).size();
    }
  } catch (const core::ParseError&) {
    throw;
  } catch (const std::exception& error) {  // rosbag::BagException, ros::Exception, std::bad_alloc
    throw core::ParseError(file.string(), 0,
                           std::string("not a readable ROS 1 bag (truncated, unindexed or not a bag): ") + error.what());
  }
}

BagReader::~BagReader() = default;

std::optional<std::string> BagReader::find(const std::string& topic) const {
  const auto found = names_in_bag_.find(global_topic(topic));
  if (found == names_in_bag_.end()) return std::nullopt;
  return found->second;
}

std::string BagReader::require(const std::string& topic, const std::vector<std::string>& types) const {
  const std::optional<std::string> name = find(topic);
  std::string expected;
  for (const auto& type : types) expected += (expected.empty() ? "" : " or ") + type;
  if (!name) throw core::ParseError(file_.string(), 0, "no topic " + global_topic(topic) + " (" + expected + ")");
  const std::string& type = topics_.at(global_topic(topic)).type;
  if (std::find(types.begin(), types.end(), type) == types.end()) {
    throw core::ParseError(file_.string(), 0,
                           "topic " + global_topic(topic) + " carries " + type + ", expected " + expected);
  }
  return *name;
}

// ---- camera -------------------------------------------------------------------------------

class BagCamera::Cursor {
 public:
  Cursor(rosbag::Bag& bag, const std::string& topic)
      : view(bag, rosbag::TopicQuery(topic)), next(view.begin()) {}
  rosbag::View view;
  rosbag::View::iterator next;
};

BagCamera::BagCamera(BagReader& bag, const CameraTopics& topics) : bag_(bag) {
  const std::string image = bag.require(topics.image, {image_type, compressed_type});
  transport_ = bag.topics().at(global_topic(topics.image)).type == image_type ? ImageTransport::raw
                                                                              : ImageTransport::compressed;
  const std::string info = bag.require(topics.camera_info, {camera_info_type});
  try {
    for (const rosbag::MessageInstance& m : rosbag::View(bag.impl().bag, rosbag::TopicQuery(info))) {
      const auto message = decoded<sensor_msgs::CameraInfo>(m);
      if (!message) continue;
      try {
        const auto distortion = to_distortion(*message);  // before either is kept
        calibration_.insert(stamp_of(*message, m), to_intrinsics(*message));
        distortion_.insert(stamp_of(*message, m), distortion);
      } catch (const core::InvalidArgument&) {
        // A malformed camera_info is skipped; none valid at all is an error below.
      }
    }
    cursor_ = std::make_unique<Cursor>(bag.impl().bag, image);
  } catch (const std::exception& error) {  // rosbag::BagException, ros::serialization::StreamOverrunException
    throw core::ParseError(bag.file().string(), 0, "reading " + global_topic(info) + ": " + error.what());
  }
  if (calibration_.empty()) {
    throw core::ParseError(bag.file().string(), 0, "no valid camera_info on " + global_topic(topics.camera_info));
  }
}

BagCamera::~BagCamera() = default;

hw::DeviceStatus BagCamera::grab(hw::Frame& frame, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  try {
    if (cursor_->next == cursor_->view.end()) return hw::DeviceStatus::end_of_stream;
    const rosbag::MessageInstance& m = *cursor_->next;
    hw::Frame next;
    // A connection of the topic whose md5sum is not its type's decodes to nothing (fuzz_bag
    // found it dereferenced).
    const auto other_type = [&] {
      return core::InvalidArgument("a " + m.getDataType() + " message whose md5sum " + m.getMD5Sum() +
                                   " is not the topic's type's");
    };
    if (transport_ == ImageTransport::raw) {
      const auto message = decoded<sensor_msgs::Image>(m);
      if (!message) throw other_type();
      next.image = to_image(*message);
      next.stamp = stamp_of(*message, m);
    } else {
      const auto message = decoded<sensor_msgs::CompressedImage>(m);
      if (!message) throw other_type();
      next.image = to_image(*message);
      next.stamp = stamp_of(*message, m);
    }
    ++cursor_->next;
    next.sequence = sequence_++;
    ++messages_;
    frame = std::move(next);
    return hw::DeviceStatus::ok;
  } catch (const std::exception& error) {  // rosbag::BagException, core::InvalidArgument
    last_error_ = bag_.file().string() + ": message " + std::to_string(sequence_) + ": " + error.what();
    ++sequence_;
    try {
      ++cursor_->next;
    } catch (const std::exception&) {
      cursor_->next = cursor_->view.end();  // the bag cannot be read past this message
    }
    return hw::DeviceStatus::invalid_reading;
  }
}

const geometry::PinholeIntrinsics<double>& BagCamera::intrinsics(core::Stamp stamp) const {
  return calibration_.in_force(stamp);
}

const geometry::PlumbBobDistortion<double>& BagCamera::distortion(core::Stamp stamp) const {
  return distortion_.in_force(stamp);
}

// ---- joints -------------------------------------------------------------------------------

BagJointStates::BagJointStates(BagReader& bag, const std::string& topic, const std::vector<std::string>& joints) {
  const std::string name = bag.require(topic, {joint_state_type});
  try {
    for (const rosbag::MessageInstance& m : rosbag::View(bag.impl().bag, rosbag::TopicQuery(name))) {
      const auto message = decoded<sensor_msgs::JointState>(m);
      if (!message || message->position.size() != message->name.size()) continue;
      const core::Stamp stamp = stamp_of(*message, m);
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t i = 0; i < message->name.size(); ++i) {
        const bool velocity = message->velocity.size() == message->name.size();
        const bool effort = message->effort.size() == message->name.size();
        joints_[message->name[i]].insert(
            stamp, JointSample{message->position[i], velocity ? message->velocity[i] : nan,
                               effort ? message->effort[i] : nan, stamp});
      }
    }
  } catch (const std::exception& error) {  // rosbag::BagException, ros::serialization::StreamOverrunException
    throw core::ParseError(bag.file().string(), 0, "reading " + global_topic(topic) + ": " + error.what());
  }
  for (const auto& joint : joints) {
    if (joints_.count(joint) == 0) {
      throw core::ParseError(bag.file().string(), 0, "joint '" + joint + "' is never named on " + global_topic(topic));
    }
  }
}

hw::DeviceStatus BagJointStates::read(const std::vector<std::string>& joints, hw::ReadingTime when,
                                      std::vector<JointSample>& samples) const {
  return joint_samples(joints_, joints, when, samples);
}

BagHead::BagHead(BagReader& bag, geometry::StereoHead<double> geometry, const std::string& joint_states,
                 HeadJointNames names)
    : geometry_(std::move(geometry)), names_(std::move(names)), joints_(bag, joint_states, names_.all()) {}

hw::DeviceStatus BagHead::command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds&,
                                  std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!goal_allowed(goal)) return hw::DeviceStatus::invalid_argument;
  ++commands_;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus BagHead::read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  std::vector<JointSample> samples;
  const hw::DeviceStatus status = joints_.read(names_.all(), when, samples);
  if (status != hw::DeviceStatus::ok) return status;
  state.joints = {samples[0].position, samples[1].position, samples[2].position};
  state.moving = joints_moving(samples, {}, 1e-3, 0.0);
  state.stamp = std::max({samples[0].stamp, samples[1].stamp, samples[2].stamp});
  return hw::DeviceStatus::ok;
}

BagLens::BagLens(BagReader& bag, geometry::ZoomLensModel<double> calibration, const std::string& joint_states,
                 std::string joint, const BagCamera* camera)
    : calibration_(std::move(calibration)), joint_(std::move(joint)), joints_(bag, joint_states, {joint_}),
      camera_(camera) {}

hw::DeviceStatus BagLens::command_position(double position, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!position_in_range(position)) return hw::DeviceStatus::invalid_argument;
  ++commands_;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus BagLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  std::vector<JointSample> samples;
  const hw::DeviceStatus status = joints_.read({joint_}, when, samples);
  if (status != hw::DeviceStatus::ok) return status;
  const JointSample& sample = samples.front();
  state.position = sample.position;
  state.intrinsics = camera_ ? camera_->intrinsics(sample.stamp)
                             : calibration_.intrinsics(calibration_.clamp_position(sample.position));
  state.distortion = camera_ ? camera_->distortion(sample.stamp)
                              : calibration_.distortion(calibration_.clamp_position(sample.position));
  state.moving = joints_moving({sample}, {}, 1e-3, 0.0);
  state.stamp = sample.stamp;
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::ros
