#include "hw/daqChannelMap.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

namespace rigbench::hw {

namespace {

/// Collects broken rules as "DaqChannelMap.<field> = <value>: <rule>", "; "-separated.
class Problems {
 public:
  template <typename T>
  void add(const std::string& field, const T& value, const std::string& rule) {
    std::ostringstream out;
    if (!message_.empty()) out << "; ";
    out << "DaqChannelMap." << field << " = " << value << ": " << rule;
    message_ += out.str();
  }
  bool report(std::string* error) const {
    if (error != nullptr) *error = message_;
    return message_.empty();
  }

 private:
  std::string message_;
};

struct NamedChannel {
  std::string name;
  const DaqAnalogChannel* channel;
  bool required;
  bool output;
};

std::vector<NamedChannel> analogChannels(const DaqChannelMap& m) {
  std::vector<NamedChannel> all;
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    all.push_back({daqSignalName("lvdt", i), &m.lvdt[k], true, false});
    all.push_back({daqSignalName("loadCell", i), &m.loadCell[k], true, false});
    all.push_back({daqSignalName("valveCurrent", i), &m.valveCurrent[k], false, false});
    all.push_back({daqSignalName("forceCommand", i), &m.forceCommand[k], true, true});
  }
  return all;
}

std::string where(int subdevice, int channel) {
  return "subdevice " + std::to_string(subdevice) + " channel " + std::to_string(channel);
}

void checkStatic(const DaqChannelMap& m, Problems* p) {
  if (m.device.empty()) p->add("device", "''", "must name the device file, e.g. /dev/comedi0");
  const std::vector<NamedChannel> all = analogChannels(m);
  for (const NamedChannel& n : all) {
    const DaqAnalogChannel& c = *n.channel;
    if (n.required && !c.connected()) {
      p->add(n.name + ".subdevice", c.subdevice, "must be >= 0 (a required signal)");
    }
    if (!n.required && c.subdevice < -1) {
      p->add(n.name + ".subdevice", c.subdevice, "must be >= 0, or -1 (not connected)");
    }
    if (!c.connected()) continue;
    if (c.channel < 0) p->add(n.name + ".channel", c.channel, "must be >= 0");
    if (c.range < 0) p->add(n.name + ".range", c.range, "must be >= 0");
    if (!std::isfinite(c.gain) || c.gain == 0.0) {
      p->add(n.name + ".gain", c.gain, "must be finite and non-zero");
    }
    if (!std::isfinite(c.offset)) p->add(n.name + ".offset", c.offset, "must be finite");
  }
  // A channel wired to two signals is a mistake in the map (inputs and outputs alike).
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      const DaqAnalogChannel& x = *all[a].channel;
      const DaqAnalogChannel& y = *all[b].channel;
      if (x.connected() && y.connected() && x.subdevice == y.subdevice && x.channel == y.channel) {
        p->add(
            all[a].name + ".channel", x.channel,
            "duplicate channel: " + where(x.subdevice, x.channel) + " is already " + all[b].name);
      }
    }
  }
  if (m.arm.subdevice < -1) {
    p->add("arm.subdevice", m.arm.subdevice, "must be >= 0, or -1 (not connected)");
  }
  if (m.arm.connected() && m.arm.channel < 0) p->add("arm.channel", m.arm.channel, "must be >= 0");
  if (!(m.minForceCommand < 0.0) || !std::isfinite(m.minForceCommand)) {
    p->add("minForceCommand", m.minForceCommand,
           "must be finite and < 0 (zero force must be commandable)");
  }
  if (!(m.maxForceCommand > 0.0) || !std::isfinite(m.maxForceCommand)) {
    p->add("maxForceCommand", m.maxForceCommand,
           "must be finite and > 0 (zero force must be commandable)");
  }
}

void checkDevice(const DaqChannelMap& m, const DaqDevice& d, Problems* p) {
  for (const NamedChannel& n : analogChannels(m)) {
    const DaqAnalogChannel& c = *n.channel;
    if (!c.connected() || c.channel < 0 || c.range < 0) continue;
    const auto sub = static_cast<unsigned>(c.subdevice);
    const auto chan = static_cast<unsigned>(c.channel);
    const DaqSubdeviceKind wanted =
        n.output ? DaqSubdeviceKind::AnalogOutput : DaqSubdeviceKind::AnalogInput;
    const DaqSubdeviceKind kind = d.kind(sub);
    if (kind != wanted) {
      p->add(n.name + ".subdevice", c.subdevice,
             std::string("must be an ") + toString(wanted) + " subdevice of " + d.fileName() +
                 " (it is " + toString(kind) + ")");
      continue;
    }
    const unsigned channels = d.channelCount(sub);
    if (chan >= channels) {
      p->add(n.name + ".channel", c.channel,
             "channel out of range: subdevice " + std::to_string(sub) + " has " +
                 std::to_string(channels) + " channels (0.." + std::to_string(channels - 1) + ")");
      continue;
    }
    const unsigned ranges = d.rangeCount(sub, chan);
    if (static_cast<unsigned>(c.range) >= ranges) {
      p->add(n.name + ".range", c.range,
             "range out of range: " + where(c.subdevice, c.channel) + " has " +
                 std::to_string(ranges) + " ranges");
      continue;
    }
    const DaqRange r = d.range(sub, chan, static_cast<unsigned>(c.range));
    if (r.maxdata == 0 || !(r.maxVolts > r.minVolts)) {
      p->add(n.name + ".range", c.range, "the card reports an empty converter range");
      continue;
    }
    if (n.output) {
      const double zeroVolts = -c.offset / c.gain;
      if (zeroVolts < r.minVolts || zeroVolts > r.maxVolts) {
        std::ostringstream rule;
        rule << "zero force needs " << zeroVolts << " V, outside the converter range ["
             << r.minVolts << ", " << r.maxVolts << "] V";
        p->add(n.name + ".offset", c.offset, rule.str());
      }
    }
  }
  if (m.arm.connected() && m.arm.channel >= 0) {
    const auto sub = static_cast<unsigned>(m.arm.subdevice);
    const DaqSubdeviceKind kind = d.kind(sub);
    if (kind != DaqSubdeviceKind::DigitalOutput && kind != DaqSubdeviceKind::DigitalIo) {
      p->add("arm.subdevice", m.arm.subdevice,
             std::string("must be a digital output or digital I/O subdevice of ") + d.fileName() +
                 " (it is " + toString(kind) + ")");
    } else if (static_cast<unsigned>(m.arm.channel) >= d.channelCount(sub)) {
      p->add("arm.channel", m.arm.channel,
             "channel out of range: subdevice " + std::to_string(sub) + " has " +
                 std::to_string(d.channelCount(sub)) + " lines");
    }
  }
}

// ---- TOML -------------------------------------------------------------------------------------

const char* typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "number";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date/time";
  }
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(source_ + ": " + key + ": " + what);
  }

  void checkKeys(const toml::table& t, const std::string& prefix,
                 const std::vector<std::string>& known) const {
    for (const auto& [key, node] : t) {
      bool ok = false;
      for (const std::string& k : known) ok = ok || k == key.str();
      if (!ok) fail(prefix + std::string(key.str()), "unknown key");
    }
  }

  void number(const toml::table& t, const std::string& prefix, const char* key, double* out) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (const auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
      *out = *v;
    } else {
      fail(prefix + key, std::string("expected a number, got ") + typeName(*n));
    }
  }

  void integer(const toml::table& t, const std::string& prefix, const char* key, int* out) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (!n->is_integer())
      fail(prefix + key, std::string("expected an integer, got ") + typeName(*n));
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < -1000000 || v > 1000000)
      fail(prefix + key, "integer " + std::to_string(v) + " too large");
    *out = static_cast<int>(v);
  }

  void boolean(const toml::table& t, const std::string& prefix, const char* key, bool* out) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (!n->is_boolean())
      fail(prefix + key, std::string("expected a boolean, got ") + typeName(*n));
    *out = *n->value<bool>();
  }

  void text(const toml::table& t, const std::string& prefix, const char* key,
            std::string* out) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (!n->is_string()) fail(prefix + key, std::string("expected a string, got ") + typeName(*n));
    *out = *n->value<std::string>();
  }

  const toml::table* table(const toml::table& t, const std::string& prefix,
                           const std::string& key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(prefix + key, std::string("expected a table, got ") + typeName(*n));
    return n->as_table();
  }

  void analog(const toml::table& root, const std::string& name, bool optional,
              DaqAnalogChannel* c) const {
    const toml::table* t = table(root, "", name);
    if (t == nullptr) {
      if (optional) c->subdevice = -1;
      return;
    }
    const std::string prefix = name + ".";
    checkKeys(*t, prefix, {"subdevice", "channel", "range", "gain", "offset"});
    integer(*t, prefix, "subdevice", &c->subdevice);
    integer(*t, prefix, "channel", &c->channel);
    integer(*t, prefix, "range", &c->range);
    number(*t, prefix, "gain", &c->gain);
    number(*t, prefix, "offset", &c->offset);
  }

 private:
  std::string source_;
};

AnalogReference referenceNamed(const Reader& r, const std::string& name) {
  if (name == "ground") return AnalogReference::Ground;
  if (name == "common") return AnalogReference::Common;
  if (name == "differential") return AnalogReference::Differential;
  if (name == "other") return AnalogReference::Other;
  r.fail("analogReference", "'" + name + "' must be one of ground, common, differential, other");
}

}  // namespace

std::string daqSignalName(const char* signal, int index) {
  return std::string(signal) + std::to_string(index + 1);
}

bool DaqChannelMap::isValid(std::string* error) const {
  Problems p;
  checkStatic(*this, &p);
  return p.report(error);
}

bool DaqChannelMap::isValidFor(const DaqDevice& card, std::string* error) const {
  Problems p;
  checkStatic(*this, &p);
  checkDevice(*this, card, &p);
  return p.report(error);
}

DaqChannelMap parseDaqChannelMap(const std::string& text, const std::string& section,
                                 const std::string& source) {
  const Reader r(source);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << source << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(out.str());
  }
  const toml::table* t = &root;
  if (!section.empty()) {
    t = root.at_path(section).as_table();
    if (t == nullptr) r.fail(section, "no such table");
  }
  DaqChannelMap m;
  std::vector<std::string> known = {"schema",          "device",          "analogReference",
                                    "minForceCommand", "maxForceCommand", "arm"};
  for (const char* s : {"lvdt", "loadCell", "valveCurrent", "forceCommand"}) {
    for (int i = 0; i < 2; ++i) known.push_back(daqSignalName(s, i));
  }
  r.checkKeys(*t, "", known);
  std::string schema = "rigbench-comedi/1";
  r.text(*t, "", "schema", &schema);
  if (schema != "rigbench-comedi/1") {
    r.fail("schema", "'" + schema + "' is not rigbench-comedi/1");
  }
  r.text(*t, "", "device", &m.device);
  std::string reference = "ground";
  r.text(*t, "", "analogReference", &reference);
  m.reference = referenceNamed(r, reference);
  r.number(*t, "", "minForceCommand", &m.minForceCommand);
  r.number(*t, "", "maxForceCommand", &m.maxForceCommand);
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.analog(*t, daqSignalName("lvdt", i), false, &m.lvdt[k]);
    r.analog(*t, daqSignalName("loadCell", i), false, &m.loadCell[k]);
    r.analog(*t, daqSignalName("valveCurrent", i), true, &m.valveCurrent[k]);
    r.analog(*t, daqSignalName("forceCommand", i), false, &m.forceCommand[k]);
  }
  if (const toml::table* arm = r.table(*t, "", "arm")) {
    r.checkKeys(*arm, "arm.", {"subdevice", "channel", "activeHigh"});
    r.integer(*arm, "arm.", "subdevice", &m.arm.subdevice);
    r.integer(*arm, "arm.", "channel", &m.arm.channel);
    r.boolean(*arm, "arm.", "activeHigh", &m.arm.activeHigh);
  } else {
    m.arm.subdevice = -1;
  }
  return m;
}

DaqChannelMap loadDaqChannelMap(const std::string& path, const std::string& section) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("DaqChannelMap: cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parseDaqChannelMap(text.str(), section, path);
}

std::string defaultDaqChannelMapFile() {
  return std::string(RIGBENCH_RESOURCE_DIR) + "/comedi.toml";
}

}  // namespace rigbench::hw
