#include "measure/history.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <utility>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/suggest.hpp"
#include "io/atomic_file.hpp"

namespace talus {

namespace {

// ------------------------------------------------------------------ probe specs

struct Token {
  std::string text;
  bool quoted = false;
};

// Words separated by white space; '...' or "..." is one word (it may hold spaces).
std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
      continue;
    }
    Token t;
    if (s[i] == '\'' || s[i] == '"') {
      const char q = s[i];
      const std::size_t e = s.find(q, i + 1);
      if (e == std::string_view::npos)
        throw Error(std::string("unterminated quote ") + q + " at column " + std::to_string(i + 1));
      t.text = std::string(s.substr(i + 1, e - i - 1));
      t.quoted = true;
      i = e + 1;
      if (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])))
        throw Error("a quoted word must be followed by a space, at column " +
                    std::to_string(i + 1));
    } else {
      const std::size_t b = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      t.text = std::string(s.substr(b, i - b));
    }
    out.push_back(std::move(t));
  }
  return out;
}

enum class Scalar {
  Time, Step, Dt, KineticEnergy, StrainEnergy, BodyWork, BoundaryWork, LocalDamping, Slip,
  Dashpot, BondBreak, MeanRatio, MaxRatio, Contacts, Balls, Cracks, CracksTension, CracksShear
};

const std::vector<std::pair<std::string, Scalar>>& scalar_probes() {
  static const std::vector<std::pair<std::string, Scalar>> v = {
      {"time", Scalar::Time},
      {"step", Scalar::Step},
      {"dt", Scalar::Dt},
      {"kinetic_energy", Scalar::KineticEnergy},
      {"strain_energy", Scalar::StrainEnergy},
      {"body_work", Scalar::BodyWork},
      {"boundary_work", Scalar::BoundaryWork},
      {"local_damping", Scalar::LocalDamping},
      {"slip", Scalar::Slip},
      {"dashpot", Scalar::Dashpot},
      {"bond_break", Scalar::BondBreak},
      {"mean_ratio", Scalar::MeanRatio},
      {"max_ratio", Scalar::MaxRatio},
      {"contacts", Scalar::Contacts},
      {"balls", Scalar::Balls},
      {"cracks", Scalar::Cracks},
      {"cracks_tension", Scalar::CracksTension},
      {"cracks_shear", Scalar::CracksShear},
  };
  return v;
}

const std::vector<std::pair<std::string, std::vector<Vec3> Balls::*>>& ball_quantities() {
  static const std::vector<std::pair<std::string, std::vector<Vec3> Balls::*>> v = {
      {"pos", &Balls::pos}, {"vel", &Balls::vel}, {"spin", &Balls::spin},
      {"force", &Balls::force}, {"disp", &Balls::disp}};
  return v;
}

const std::vector<std::pair<std::string, Vec3 Wall::*>>& wall_quantities() {
  static const std::vector<std::pair<std::string, Vec3 Wall::*>> v = {
      {"pos", &Wall::pivot}, {"vel", &Wall::velocity}, {"force", &Wall::force},
      {"moment", &Wall::moment}, {"disp", &Wall::disp}};
  return v;
}

const std::vector<std::string>& components() {
  static const std::vector<std::string> v = {"x", "y", "z", "mag"};
  return v;
}

template <class T>
std::vector<std::string> keys(const std::vector<std::pair<std::string, T>>& v) {
  std::vector<std::string> out;
  for (const auto& [k, x] : v) out.push_back(k);
  return out;
}

template <class T>
T lookup(const std::vector<std::pair<std::string, T>>& v, const std::string& key,
         std::string_view what, std::string_view where) {
  for (const auto& [k, x] : v)
    if (k == key) return x;
  throw_unknown(what, key, where, keys(v));
}

int component_of(const std::string& key, std::string_view where) {
  const auto& c = components();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == key) return int(i);
  throw_unknown("component", key, where, c);
}

// A positive integer id, or 0 when `t` is not all digits.
std::uint64_t parse_id(const Token& t) {
  if (t.quoted || t.text.empty() ||
      !std::all_of(t.text.begin(), t.text.end(),
                   [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return 0;
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
  if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size()) return 0;
  return v;
}

struct Probe {
  enum Kind { ScalarProbe, BallProbe, WallProbe } kind = ScalarProbe;
  Scalar scalar = Scalar::Time;
  BallId ball = 0;
  WallId wall = 0;          // 0 with a wall name
  std::string wall_name;
  std::vector<Vec3> Balls::*ball_column = nullptr;
  Vec3 Wall::*wall_member = nullptr;
  int component = 0;  // 0..2, 3: magnitude
};

Probe parse_probe(std::string_view spec) {
  const auto t = tokenize(spec);
  if (t.empty()) throw Error("empty probe");
  std::vector<std::string> first = keys(scalar_probes());
  first.push_back("ball");
  first.push_back("wall");
  Probe p;
  const std::string& w = t[0].text;
  if (w == "ball" || w == "wall") {
    const bool ball = w == "ball";
    if (t.size() != 4)
      throw Error(std::string("expected '") + w + (ball ? " <id>" : " <id or name>") +
                  " <quantity> <component>' (" + std::to_string(t.size()) + " words given)");
    if (ball) {
      p.kind = Probe::BallProbe;
      p.ball = parse_id(t[1]);
      if (p.ball == 0)
        throw Error("invalid ball id '" + t[1].text + "' (must be a positive integer)");
      p.ball_column = lookup(ball_quantities(), t[2].text, "quantity", "ball");
    } else {
      p.kind = Probe::WallProbe;
      const std::uint64_t id = parse_id(t[1]);
      if (id > 0xffffffffull) throw Error("invalid wall id '" + t[1].text + "' (too large)");
      p.wall = WallId(id);
      if (p.wall == 0) {
        if (t[1].text.empty() || (!t[1].quoted && t[1].text.find_first_not_of("0123456789") ==
                                                      std::string::npos))
          throw Error("invalid wall '" + t[1].text + "' (an id >= 1 or a name)");
        p.wall_name = t[1].text;
      }
      p.wall_member = lookup(wall_quantities(), t[2].text, "quantity", "wall");
    }
    p.component = component_of(t[3].text, w);
    return p;
  }
  const auto& sp = scalar_probes();
  const auto it = std::find_if(sp.begin(), sp.end(), [&](const auto& e) { return e.first == w; });
  if (it == sp.end()) throw_unknown("probe", w, "", first);
  p.scalar = it->second;
  if (t.size() != 1)
    throw Error("probe '" + w + "' takes no further words (got '" + t[1].text + "')");
  return p;
}

double component(const Vec3& v, int c) { return c == 3 ? v.norm() : v[c]; }

double count_cracks(const Model& m, std::uint8_t mode) {
  return double(std::count_if(m.cracks.begin(), m.cracks.end(),
                              [mode](const Crack& c) { return c.mode == mode; }));
}

std::string wall_label(const Probe& p) {
  return p.wall ? "wall " + std::to_string(p.wall) : "wall '" + p.wall_name + "'";
}

// The sampler of a parsed probe. A wall given by name is resolved to its id in `m`.
// With `require_exists`, a missing ball or wall is an error now; otherwise the sampler
// throws when it runs.
std::function<double(const Model&)> make_sampler(const Probe& p, const Model& m,
                                                 bool require_exists) {
  switch (p.kind) {
    case Probe::ScalarProbe:
      switch (p.scalar) {
        case Scalar::Time: return [](const Model& x) { return x.time(); };
        case Scalar::Step: return [](const Model& x) { return double(x.step()); };
        case Scalar::Dt: return [](const Model& x) { return x.dt(); };
        case Scalar::KineticEnergy: return [](const Model& x) { return x.kinetic_energy(); };
        case Scalar::StrainEnergy: return [](const Model& x) { return x.strain_energy(); };
        case Scalar::BodyWork: return [](const Model& x) { return x.energy().body_work; };
        case Scalar::BoundaryWork: return [](const Model& x) { return x.energy().boundary_work; };
        case Scalar::LocalDamping: return [](const Model& x) { return x.energy().local_damping; };
        case Scalar::Slip: return [](const Model& x) { return x.energy().slip; };
        case Scalar::Dashpot: return [](const Model& x) { return x.energy().dashpot; };
        case Scalar::BondBreak: return [](const Model& x) { return x.energy().bond_break; };
        case Scalar::MeanRatio: return [](const Model& x) { return x.unbalanced_ratios().first; };
        case Scalar::MaxRatio: return [](const Model& x) { return x.unbalanced_ratios().second; };
        case Scalar::Contacts: return [](const Model& x) { return double(x.contact_count()); };
        case Scalar::Balls: return [](const Model& x) { return double(x.balls.size()); };
        case Scalar::Cracks: return [](const Model& x) { return double(x.cracks.size()); };
        case Scalar::CracksTension:
          return [](const Model& x) { return count_cracks(x, Crack::Tension); };
        case Scalar::CracksShear:
          return [](const Model& x) { return count_cracks(x, Crack::Shear); };
      }
      break;
    case Probe::BallProbe: {
      if (require_exists) m.balls.slot(p.ball);  // error naming the ball
      return [id = p.ball, col = p.ball_column, c = p.component](const Model& x) {
        const auto s = x.balls.find(id);
        if (!s) throw Error("ball " + std::to_string(id) + " no longer exists");
        return component((x.balls.*col)[*s], c);
      };
    }
    case Probe::WallProbe: {
      WallId id = p.wall;
      bool found = false;
      std::vector<std::string> names;
      for (const auto& w : m.walls) {
        names.push_back(w.name);
        if (id ? w.id == id : w.name == p.wall_name) {
          id = w.id;
          found = true;
          break;
        }
      }
      if (!found && require_exists) {
        if (p.wall) throw Error("wall " + std::to_string(p.wall) + ": no such wall");
        throw_unknown("wall", p.wall_name, "", names);
      }
      if (!found && !p.wall) {
        return [label = wall_label(p)](const Model&) -> double {
          throw Error(label + " does not exist");
        };
      }
      return [id, label = wall_label(p), member = p.wall_member,
              c = p.component](const Model& x) {
        std::size_t k = 0;
        try {
          k = x.wall_index(id);
        } catch (const Error&) {
          throw Error(label + " no longer exists");
        }
        return component(x.walls[k].*member, c);
      };
    }
  }
  throw Error("internal error: unknown probe kind");
}

std::string history_label(std::string_view name) { return "history '" + std::string(name) + "'"; }

void check_name_and_every(std::string_view name, std::uint64_t every) {
  if (name.empty()) throw Error("history: the name must not be empty");
  if (every == 0) throw Error(history_label(name) + ": invalid every 0 (must be >= 1)");
}

// A CSV cell holding `s`, quoted when needed (RFC 4180).
std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// %.17g, independent of the C locale.
void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

}  // namespace

void check_probe(std::string_view probe) { parse_probe(probe); }

// ------------------------------------------------------------------ Histories

History& Histories::add(const Model& m, std::string name, std::string probe,
                        std::uint64_t every) {
  check_name_and_every(name, every);
  if (find(name)) throw Error(history_label(name) + ": a history with this name exists");
  if (probe.empty())
    throw Error(history_label(name) + ": empty probe (use add_custom for a custom history)");
  History h;
  try {
    h.sampler = make_sampler(parse_probe(probe), m, true);
  } catch (const Error& e) {
    throw Error(history_label(name) + ": invalid probe '" + probe + "': " + e.what());
  }
  h.name = std::move(name);
  h.probe = std::move(probe);
  h.every = every;
  list_.push_back(std::move(h));
  return list_.back();
}

History& Histories::add_custom(std::string name, std::function<double(const Model&)> f,
                               std::uint64_t every) {
  check_name_and_every(name, every);
  if (!f) throw Error(history_label(name) + ": the sampler function is empty");
  if (History* h = find(name)) {
    if (!h->probe.empty())
      throw Error(history_label(name) + ": a history with this name exists (probe '" +
                  h->probe + "')");
    h->sampler = std::move(f);
    h->every = every;
    return *h;
  }
  History h;
  h.name = std::move(name);
  h.every = every;
  h.sampler = std::move(f);
  list_.push_back(std::move(h));
  return list_.back();
}

void Histories::sample(const Model& m) {
  const std::uint64_t step = m.step();
  std::size_t i = 0;
  sampled_.clear();
  try {
    for (; i < list_.size(); ++i) {
      History& h = list_[i];
      if (!h.sampler || step % h.every != 0) continue;
      if (!h.steps.empty() && h.steps.back() == step) continue;  // sampled already
      const double v = h.sampler(m);
      h.steps.push_back(step);
      h.times.push_back(m.time());
      h.values.push_back(v);
      sampled_.push_back(i);
    }
  } catch (...) {
    // No history gets a sample at this step unless all of them do.
    for (const std::size_t k : sampled_) {
      History& h = list_[k];
      h.steps.pop_back();
      h.times.pop_back();
      h.values.pop_back();
    }
    sampled_.clear();
    const std::size_t failed = i;
    try {
      throw;
    } catch (const Error& e) {
      throw Error(history_label(list_[failed].name) + " at step " + std::to_string(step) +
                  ": " + e.what());
    }
  }
}

const History* Histories::find(std::string_view name) const {
  for (const auto& h : list_)
    if (h.name == name) return &h;
  return nullptr;
}

History* Histories::find(std::string_view name) {
  for (auto& h : list_)
    if (h.name == name) return &h;
  return nullptr;
}

const History& Histories::get(std::string_view name) const {
  if (const History* h = find(name)) return *h;
  std::vector<std::string> names;
  for (const auto& h : list_) names.push_back(h.name);
  throw_unknown("history", name, "", names);
}

void Histories::remove(std::string_view name) {
  const History& h = get(name);  // error with close matches
  list_.erase(list_.begin() + (&h - list_.data()));
}

void Histories::clear() { list_.clear(); }

const std::vector<History>& Histories::all() const { return list_; }
std::vector<History>& Histories::all() { return list_; }

void Histories::write_csv(const std::string& path, const std::vector<std::string>& names) const {
  std::vector<const History*> cols;
  if (names.empty()) {
    for (const auto& h : list_) cols.push_back(&h);
  } else {
    for (const auto& n : names) {
      try {
        cols.push_back(&get(n));
      } catch (const Error& e) {
        throw Error("cannot write '" + path + "': " + e.what());
      }
    }
  }
  std::vector<std::uint64_t> rows;
  for (const History* h : cols) rows.insert(rows.end(), h->steps.begin(), h->steps.end());
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());

  std::string out = "step,time";
  for (const History* h : cols) {
    out += ',';
    out += csv_text(h->name);
  }
  out += "\n";
  std::vector<std::size_t> at(cols.size(), 0);  // per history: its next sample
  for (const std::uint64_t step : rows) {
    std::string cells;
    bool have_time = false;
    double time = 0;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const History& h = *cols[k];
      std::size_t& i = at[k];
      while (i < h.steps.size() && h.steps[i] < step) ++i;
      cells += ",";
      if (i < h.steps.size() && h.steps[i] == step) {
        if (!have_time) time = h.times[i], have_time = true;
        append_number(cells, h.values[i]);
        ++i;
      }
    }
    out += std::to_string(step);
    out += ",";
    append_number(out, time);
    out += cells;
    out += "\n";
  }
  write_text_atomically(path, out);
}

void Histories::restore(const Model& m, std::vector<History> saved) {
  for (std::size_t k = 0; k < saved.size(); ++k) {
    History& h = saved[k];
    check_name_and_every(h.name, h.every);
    for (std::size_t j = 0; j < k; ++j)
      if (saved[j].name == h.name) throw Error(history_label(h.name) + ": name used twice");
    if (h.times.size() != h.steps.size() || h.values.size() != h.steps.size())
      throw Error(history_label(h.name) + ": " + std::to_string(h.steps.size()) + " steps, " +
                  std::to_string(h.times.size()) + " times and " +
                  std::to_string(h.values.size()) + " values");
    h.sampler = nullptr;
    if (!h.probe.empty()) {
      try {
        h.sampler = make_sampler(parse_probe(h.probe), m, false);
      } catch (const Error& e) {
        throw Error(history_label(h.name) + ": invalid probe '" + h.probe + "': " + e.what());
      }
    }
  }
  list_ = std::move(saved);
}

}  // namespace talus
