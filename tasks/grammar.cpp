#include "tasks/grammar.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "common/error.hpp"

namespace lfh::tasks {
namespace {

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

// The template words, besides object and fixture names.
const std::set<std::string>& grammar_words() {
  static const std::set<std::string> w = {"pick", "up",   "lift",  "the",  "put",  "place",   "on",    "in",
                                          "into", "onto", "move",  "near", "push", "left",    "right", "forward",
                                          "back", "open", "close", "to",   "of",   "towards", "next"};
  return w;
}

struct Cursor {
  const std::vector<std::string>& w;
  const std::string& text;
  size_t i = 0;
  bool eat(const std::string& word) {
    if (i < w.size() && w[i] == word) {
      ++i;
      return true;
    }
    return false;
  }
  bool done() const { return i == w.size(); }
  [[noreturn]] void fail(const std::string& why) const { throw Error("instruction '" + text + "': " + why); }
  // "the" + the longest scene name that matches here.
  std::string name(const std::vector<std::string>& names, const char* kind) {
    if (!eat("the")) fail("expected 'the' before the " + std::string(kind) + " at word " + std::to_string(i + 1));
    std::string best;
    size_t best_len = 0;
    for (const auto& n : names) {
      const auto nw = words(n);
      if (nw.size() > best_len && i + nw.size() <= w.size() && std::equal(nw.begin(), nw.end(), w.begin() + i)) {
        best = n;
        best_len = nw.size();
      }
    }
    if (best_len == 0) {
      const std::string got = i < w.size() ? w[i] : "(end)";
      fail("'" + got + "' at word " + std::to_string(i + 1) + " is not a " + kind + " in this scene");
    }
    i += best_len;
    return best;
  }
};

Direction direction_word(const std::string& w) {
  if (w == "left") return Direction::Left;
  if (w == "right") return Direction::Right;
  if (w == "forward") return Direction::Forward;
  if (w == "back") return Direction::Back;
  return Direction::None;
}

}  // namespace

const char* to_string(Pred p) {
  switch (p) {
    case Pred::Lifted:
      return "Lifted";
    case Pred::On:
      return "On";
    case Pred::In:
      return "In";
    case Pred::Near:
      return "Near";
    case Pred::Pushed:
      return "Pushed";
    case Pred::Open:
      return "Open";
    case Pred::Closed:
      return "Closed";
  }
  return "?";
}

const char* to_string(Direction d) {
  switch (d) {
    case Direction::Left:
      return "left";
    case Direction::Right:
      return "right";
    case Direction::Forward:
      return "forward";
    case Direction::Back:
      return "back";
    case Direction::None:
      return "";
  }
  return "?";
}

std::string normalize(const std::string& text) {
  std::string s;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u))
      s += static_cast<char>(std::tolower(u));
    else if (std::isspace(u) || c == '-' || c == '_')
      s += ' ';
    // other punctuation is dropped
  }
  std::string out;
  for (const auto& w : words(s)) out += (out.empty() ? "" : " ") + w;
  return out;
}

std::vector<std::string> vocabulary(const SceneVocabulary& scene) {
  std::set<std::string> v(grammar_words().begin(), grammar_words().end());
  for (const auto& n : scene.objects)
    for (const auto& w : words(normalize(n))) v.insert(w);
  for (const auto& n : scene.fixtures)
    for (const auto& w : words(normalize(n))) v.insert(w);
  return {v.begin(), v.end()};
}

Goal parse(const std::string& instruction, const SceneVocabulary& scene) {
  const std::string text = normalize(instruction);
  const auto w = words(text);
  if (w.empty()) throw Error("instruction '" + instruction + "' is empty");
  const auto vocab = vocabulary(scene);
  for (size_t k = 0; k < w.size(); ++k)
    if (!std::binary_search(vocab.begin(), vocab.end(), w[k]))
      throw Error("instruction '" + instruction + "': unknown word '" + w[k] + "' at word " + std::to_string(k + 1));

  Cursor c{w, instruction};
  Goal g;
  if (c.eat("pick")) {
    if (!c.eat("up")) c.fail("expected 'pick up'");
    g.pred = Pred::Lifted;
    g.object = c.name(scene.objects, "object");
  } else if (c.eat("lift")) {
    g.pred = Pred::Lifted;
    g.object = c.name(scene.objects, "object");
  } else if (c.eat("put") || c.eat("place")) {
    g.object = c.name(scene.objects, "object");
    if (c.eat("on") || c.eat("onto"))
      g.pred = Pred::On;
    else if (c.eat("in") || c.eat("into"))
      g.pred = Pred::In;
    else
      c.fail("expected 'on' or 'in' at word " + std::to_string(c.i + 1));
    g.target = c.name(scene.objects, "object");
  } else if (c.eat("move")) {
    g.pred = Pred::Near;
    g.object = c.name(scene.objects, "object");
    if (!c.eat("near") && !(c.eat("next") && c.eat("to"))) c.fail("expected 'near' at word " + std::to_string(c.i + 1));
    g.target = c.name(scene.objects, "object");
  } else if (c.eat("push")) {
    g.pred = Pred::Pushed;
    g.object = c.name(scene.objects, "object");
    c.eat("to") && c.eat("the");
    c.eat("towards") && c.eat("the");
    if (c.done()) c.fail("expected a direction (left, right, forward, back)");
    g.direction = direction_word(w[c.i]);
    if (g.direction == Direction::None) c.fail("'" + w[c.i] + "' is not a direction (left, right, forward, back)");
    ++c.i;
  } else if (c.eat("open")) {
    g.pred = Pred::Open;
    g.object = c.name(scene.fixtures, "fixture");
  } else if (c.eat("close")) {
    g.pred = Pred::Closed;
    g.object = c.name(scene.fixtures, "fixture");
  } else {
    c.fail("no template starts with '" + w[0] + "' (pick up, lift, put, place, move, push, open, close)");
  }
  if (!c.done()) c.fail("unexpected '" + w[c.i] + "' at word " + std::to_string(c.i + 1));
  if (!g.target.empty() && g.target == g.object) c.fail("the object and the target are the same");
  return g;
}

std::string describe(const Goal& g) {
  switch (g.pred) {
    case Pred::Lifted:
      return "pick up the " + g.object;
    case Pred::On:
      return "put the " + g.object + " on the " + g.target;
    case Pred::In:
      return "put the " + g.object + " in the " + g.target;
    case Pred::Near:
      return "move the " + g.object + " near the " + g.target;
    case Pred::Pushed:
      return "push the " + g.object + " " + to_string(g.direction);
    case Pred::Open:
      return "open the " + g.object;
    case Pred::Closed:
      return "close the " + g.object;
  }
  return "";
}

std::string SharedParts::name() const {
  std::string n;
  for (const auto& [has, part] : {std::pair{verb, "verb"}, {object, "object"}, {relation, "relation"}})
    if (has) n += (n.empty() ? "" : "+") + std::string(part);
  return n.empty() ? "nothing" : n;
}

SharedParts shared_parts(const Goal& a, const Goal& b) {
  SharedParts s;
  s.verb = a.pred == b.pred;
  s.object = a.object == b.object;
  const bool a_dir = a.direction != Direction::None, b_dir = b.direction != Direction::None;
  s.relation = (a_dir && b_dir && a.direction == b.direction) || (!a.target.empty() && a.target == b.target);
  return s;
}

std::string paraphrase(const Goal& g) {
  switch (g.pred) {
    case Pred::Lifted:
      return "lift the " + g.object;
    case Pred::On:
      return "place the " + g.object + " onto the " + g.target;
    case Pred::In:
      return "place the " + g.object + " into the " + g.target;
    case Pred::Near:
      return "move the " + g.object + " next to the " + g.target;
    case Pred::Pushed:
      return "push the " + g.object + " towards the " + to_string(g.direction);
    case Pred::Open:
      return "open the " + g.object;
    case Pred::Closed:
      return "close the " + g.object;
  }
  return "";
}

}  // namespace lfh::tasks
