#include "vision/onnx_graph.h"

#include <algorithm>
#include <cstring>
#include <string_view>

namespace kenning::vision {
namespace {

// Protobuf wire types (https://protobuf.dev/programming-guides/encoding/).
constexpr int kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5;

//! One protobuf message: a cursor over its bytes.
class Reader {
 public:
  explicit Reader(std::span<const uint8_t> bytes) : p_(bytes.data()), end_(p_ + bytes.size()) {}

  bool done() const { return p_ == end_; }

  //! Reads the next field's key. False (with `error` set) on malformed input.
  bool Next(int* field, int* wire) {
    uint64_t key = 0;
    if (!Varint(&key)) return false;
    *field = static_cast<int>(key >> 3);
    *wire = static_cast<int>(key & 7);
    return true;
  }

  bool Varint(uint64_t* out) {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p_ == end_) return Fail("truncated varint");
      const uint8_t b = *p_++;
      v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) {
        *out = v;
        return true;
      }
    }
    return Fail("varint longer than 10 bytes");
  }

  bool Bytes(std::span<const uint8_t>* out) {
    uint64_t n = 0;
    if (!Varint(&n)) return false;
    if (n > static_cast<uint64_t>(end_ - p_)) return Fail("length beyond the end of the message");
    *out = std::span<const uint8_t>(p_, static_cast<size_t>(n));
    p_ += n;
    return true;
  }

  bool String(std::string* out) {
    std::span<const uint8_t> b;
    if (!Bytes(&b)) return false;
    out->assign(reinterpret_cast<const char*>(b.data()), b.size());
    return true;
  }

  bool Fixed32(uint32_t* out) {
    if (end_ - p_ < 4) return Fail("truncated 32-bit field");
    std::memcpy(out, p_, 4);
    p_ += 4;
    return true;
  }

  //! Skips a field of any wire type.
  bool Skip(int wire) {
    uint64_t v = 0;
    std::span<const uint8_t> b;
    switch (wire) {
      case kVarint: return Varint(&v);
      case kFixed64:
        if (end_ - p_ < 8) return Fail("truncated 64-bit field");
        p_ += 8;
        return true;
      case kLengthDelimited: return Bytes(&b);
      case kFixed32:
        if (end_ - p_ < 4) return Fail("truncated 32-bit field");
        p_ += 4;
        return true;
      default: return Fail("unsupported wire type " + std::to_string(wire));
    }
  }

  //! A repeated varint field, packed (one length-delimited run) or not.
  bool RepeatedVarint(int wire, std::vector<int64_t>* out) {
    uint64_t v = 0;
    if (wire == kVarint) {
      if (!Varint(&v)) return false;
      out->push_back(static_cast<int64_t>(v));
      return true;
    }
    if (wire != kLengthDelimited)
      return Fail("repeated integer with wire type " + std::to_string(wire));
    std::span<const uint8_t> b;
    if (!Bytes(&b)) return false;
    Reader packed(b);
    while (!packed.done()) {
      if (!packed.Varint(&v)) return Fail(packed.error());
      out->push_back(static_cast<int64_t>(v));
    }
    return true;
  }

  //! A repeated float field, packed or not.
  bool RepeatedFloat(int wire, std::vector<double>* out) {
    uint32_t bits = 0;
    float f = 0;
    if (wire == kFixed32) {
      if (!Fixed32(&bits)) return false;
      std::memcpy(&f, &bits, 4);
      out->push_back(f);
      return true;
    }
    if (wire != kLengthDelimited)
      return Fail("repeated float with wire type " + std::to_string(wire));
    std::span<const uint8_t> b;
    if (!Bytes(&b)) return false;
    if (b.size() % 4 != 0) return Fail("packed floats not a multiple of 4 bytes");
    for (size_t i = 0; i < b.size(); i += 4) {
      std::memcpy(&f, b.data() + i, 4);
      out->push_back(f);
    }
    return true;
  }

  const std::string& error() const { return error_; }

 private:
  bool Fail(std::string why) {
    error_ = std::move(why);
    return false;
  }

  const uint8_t* p_;
  const uint8_t* end_;
  std::string error_;
};

Status Malformed(std::string_view what, const Reader& r) {
  return DataLossError("ONNX model: malformed " + std::string(what) + " (" + r.error() +
                       "); check that the file is a complete .onnx model");
}

template <typename T>
void AppendRaw(std::span<const uint8_t> raw, std::vector<double>* out) {
  for (size_t i = 0; i + sizeof(T) <= raw.size(); i += sizeof(T)) {
    T v;
    std::memcpy(&v, raw.data() + i, sizeof(T));
    out->push_back(static_cast<double>(v));
  }
}

Status DecodeRaw(std::span<const uint8_t> raw, OnnxTensor* t) {
  size_t width = 0;
  switch (t->data_type) {
    case OnnxTensor::kFloat:
      width = 4;
      AppendRaw<float>(raw, &t->values);
      break;
    case OnnxTensor::kUint8:
      width = 1;
      AppendRaw<uint8_t>(raw, &t->values);
      break;
    case OnnxTensor::kInt8:
      width = 1;
      AppendRaw<int8_t>(raw, &t->values);
      break;
    case OnnxTensor::kInt32:
      width = 4;
      AppendRaw<int32_t>(raw, &t->values);
      break;
    case OnnxTensor::kInt64:
      width = 8;
      AppendRaw<int64_t>(raw, &t->values);
      break;
    case OnnxTensor::kDouble:
      width = 8;
      AppendRaw<double>(raw, &t->values);
      break;
    default:
      return DataLossError("ONNX initializer '" + t->name + "' has data type " +
                           std::to_string(t->data_type) + ", which this reader does not decode");
  }
  if (raw.size() % width != 0) {
    return DataLossError("ONNX initializer '" + t->name + "': raw data of " +
                         std::to_string(raw.size()) + " bytes is not a whole number of elements");
  }
  return Status::Ok();
}

StatusOr<OnnxTensor> ParseTensor(std::span<const uint8_t> bytes) {
  Reader r(bytes);
  OnnxTensor t;
  std::span<const uint8_t> raw;
  bool has_raw = false;
  std::vector<int64_t> ints;
  int field = 0, wire = 0;
  while (!r.done()) {
    if (!r.Next(&field, &wire)) return Malformed("tensor", r);
    bool ok = true;
    uint64_t v = 0;
    switch (field) {
      case 1: ok = r.RepeatedVarint(wire, &t.dims); break;
      case 2:
        ok = r.Varint(&v);
        t.data_type = static_cast<int32_t>(v);
        break;
      case 4: ok = r.RepeatedFloat(wire, &t.values); break;
      case 5:  // int32_data: also holds uint8 and int8 values
      case 7: ok = r.RepeatedVarint(wire, &ints); break;  // int64_data
      case 8: ok = r.String(&t.name); break;
      case 9:
        ok = r.Bytes(&raw);
        has_raw = true;
        break;
      default: ok = r.Skip(wire);
    }
    if (!ok) return Malformed("tensor", r);
  }
  for (int64_t i : ints) {
    // int32_data holds an int32 as a sign-extended varint; int64_data an int64.
    t.values.push_back(t.data_type == OnnxTensor::kInt64
                           ? static_cast<double>(i)
                           : static_cast<double>(static_cast<int32_t>(i)));
  }
  int64_t count = 1;
  for (int64_t d : t.dims) {
    if (d < 0 || (d > 0 && count > (int64_t{1} << 40) / d)) {
      return DataLossError("ONNX initializer '" + t.name + "' has a dimension of " +
                           std::to_string(d) + ", negative or too large");
    }
    count *= d;
  }
  if (has_raw) KENNING_RETURN_IF_ERROR(DecodeRaw(raw, &t));
  if (!has_raw && (t.data_type == OnnxTensor::kInt8 || t.data_type == OnnxTensor::kUint8)) {
    // int32_data may hold any int32 for an 8-bit tensor; raw bytes cannot
    const double lo = t.data_type == OnnxTensor::kInt8 ? -128 : 0,
                 hi = t.data_type == OnnxTensor::kInt8 ? 127 : 255;
    if (std::any_of(t.values.begin(), t.values.end(), [&](double v) { return v < lo || v > hi; })) {
      return DataLossError("ONNX initializer '" + t.name +
                           "' holds a value outside its 8-bit type");
    }
  }
  if (static_cast<int64_t>(t.values.size()) != count) {
    return DataLossError("ONNX initializer '" + t.name + "' holds " +
                         std::to_string(t.values.size()) + " values but its dims say " +
                         std::to_string(t.Count()));
  }
  return t;
}

StatusOr<std::pair<std::string, OnnxAttribute>> ParseAttribute(std::span<const uint8_t> bytes) {
  Reader r(bytes);
  std::pair<std::string, OnnxAttribute> out;
  int field = 0, wire = 0;
  while (!r.done()) {
    if (!r.Next(&field, &wire)) return Malformed("attribute", r);
    bool ok = true;
    uint64_t v = 0;
    uint32_t bits = 0;
    if (field == 1) {
      ok = r.String(&out.first);
    } else if (field == 2 && wire == kFixed32) {
      ok = r.Fixed32(&bits);
      std::memcpy(&out.second.f, &bits, 4);
    } else if (field == 3 && wire == kVarint) {
      ok = r.Varint(&v);
      out.second.i = static_cast<int64_t>(v);
    } else if (field == 8) {
      ok = r.RepeatedVarint(wire, &out.second.ints);
    } else {
      ok = r.Skip(wire);
    }
    if (!ok) return Malformed("attribute", r);
  }
  return out;
}

StatusOr<OnnxNode> ParseNode(std::span<const uint8_t> bytes) {
  Reader r(bytes);
  OnnxNode n;
  int field = 0, wire = 0;
  while (!r.done()) {
    if (!r.Next(&field, &wire)) return Malformed("node", r);
    bool ok = true;
    std::string s;
    std::span<const uint8_t> b;
    switch (field) {
      case 1:
        ok = r.String(&s);
        n.inputs.push_back(s);
        break;
      case 2:
        ok = r.String(&s);
        n.outputs.push_back(s);
        break;
      case 3: ok = r.String(&n.name); break;
      case 4: ok = r.String(&n.op_type); break;
      case 5: {
        ok = r.Bytes(&b);
        if (!ok) break;
        KENNING_ASSIGN_OR_RETURN(auto attribute, ParseAttribute(b));
        n.attributes[attribute.first] = std::move(attribute.second);
        break;
      }
      case 7: ok = r.String(&n.domain); break;
      default: ok = r.Skip(wire);
    }
    if (!ok) return Malformed("node", r);
  }
  return n;
}

Status ParseGraph(std::span<const uint8_t> bytes, OnnxGraph* g) {
  Reader r(bytes);
  int field = 0, wire = 0;
  while (!r.done()) {
    if (!r.Next(&field, &wire)) return Malformed("graph", r);
    if ((field == 1 || field == 5) && wire == kLengthDelimited) {
      std::span<const uint8_t> b;
      if (!r.Bytes(&b)) return Malformed("graph", r);
      if (field == 1) {
        KENNING_ASSIGN_OR_RETURN(OnnxNode n, ParseNode(b));
        g->nodes.push_back(std::move(n));
      } else {
        KENNING_ASSIGN_OR_RETURN(OnnxTensor t, ParseTensor(b));
        std::string name = t.name;
        g->initializers[name] = std::move(t);
      }
    } else if (!r.Skip(wire)) {
      return Malformed("graph", r);
    }
  }
  return Status::Ok();
}

}  // namespace

int64_t OnnxTensor::Count() const {
  int64_t n = 1;
  for (int64_t d : dims) n *= d;
  return n;
}

std::vector<int64_t> OnnxNode::Ints(const std::string& attribute,
                                    std::vector<int64_t> fallback) const {
  auto it = attributes.find(attribute);
  return it == attributes.end() ? fallback : it->second.ints;
}

int64_t OnnxNode::Int(const std::string& attribute, int64_t fallback) const {
  auto it = attributes.find(attribute);
  return it == attributes.end() ? fallback : it->second.i;
}

const OnnxTensor* OnnxGraph::Initializer(const std::string& name) const {
  auto it = initializers.find(name);
  return it == initializers.end() ? nullptr : &it->second;
}

StatusOr<OnnxGraph> ParseOnnxModel(std::span<const uint8_t> bytes) {
  Reader r(bytes);
  OnnxGraph g;
  bool has_graph = false;
  int field = 0, wire = 0;
  while (!r.done()) {
    if (!r.Next(&field, &wire)) return Malformed("model", r);
    if (field == 7 && wire == kLengthDelimited) {
      std::span<const uint8_t> b;
      if (!r.Bytes(&b)) return Malformed("model", r);
      KENNING_RETURN_IF_ERROR(ParseGraph(b, &g));
      has_graph = true;
    } else if (!r.Skip(wire)) {
      return Malformed("model", r);
    }
  }
  if (!has_graph)
    return DataLossError("ONNX model has no graph; check that the file is an .onnx model");
  return g;
}

}  // namespace kenning::vision
