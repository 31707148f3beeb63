// YAML text -> nodes with bounded work (yaml_load.hpp).
#include "yaml_load.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>
#include <string_view>

#include "yaml_archive.hpp"

namespace fleetform::scenario {
namespace {

/// The name of the alias at `mark` ("*a"), read from the text: yaml-cpp's events only carry the
/// anchor's number.
std::string alias_name(const std::string& text, const YAML::Mark& mark) {
  const std::size_t bom = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  std::size_t begin = mark.pos < 0 ? text.size() : static_cast<std::size_t>(mark.pos) + bom;
  std::size_t end = begin;
  while (end < text.size() && std::string_view(" \t\r\n,[]{}").find(text[end]) == std::string::npos)
    ++end;
  return begin < text.size() && text[begin] == '*' ? text.substr(begin, end - begin) : "*";
}

/// Follows the parser's events of each document and throws a YamlLimitError where the expanded
/// tree would exceed the limits of yaml_load.hpp. The parser recurses once per nested collection
/// before it reports the next event, so throwing at the opening of a too-deep one bounds that
/// recursion too. Per anchor it keeps the size and height of what the anchor names: an alias adds
/// those without walking anything.
class LimitCheck : public YAML::EventHandler {
 public:
  explicit LimitCheck(const std::string& text) : text_(text) {}

  /// Where the last document started (see load_all).
  YAML::Mark document_start;

  void OnDocumentStart(const YAML::Mark& mark) override {
    document_start = mark;
    open_.clear();
    anchors_.clear();  // anchor numbers start again in every document
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { leaf(anchor, {1, 0}); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(anchor, {1, 0});
    if (!open_.empty()) open_.back().last_scalar = value;
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override;
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  /// The expanded size (nodes) and height (nested collections) of a node.
  struct Extent {
    std::uint64_t nodes = 0;
    int height = 0;
  };
  struct Open {
    YAML::anchor_t anchor = YAML::NullAnchor;
    bool map = false;
    std::size_t children = 0;  // for a map: keys and values
    std::string last_scalar;   // for a map: the key of the value being read
    Extent extent{1, 1};
  };

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map);
  void close();
  void leaf(YAML::anchor_t anchor, Extent extent);
  void add(Extent extent);
  bool is_open(YAML::anchor_t anchor) const;
  std::string key_path() const;
  [[noreturn]] void too_deep(const YAML::Mark& mark) const;

  const std::string& text_;
  std::vector<Open> open_;
  std::vector<Extent> anchors_;  // by anchor number, once its node is complete
  std::uint64_t alias_nodes_ = 0;
};

void LimitCheck::open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
  if (open_.size() >= static_cast<std::size_t>(kMaxYamlDepth)) too_deep(mark);
  Open frame;
  frame.anchor = anchor;
  frame.map = map;
  open_.push_back(std::move(frame));
}

void LimitCheck::close() {
  const Open frame = std::move(open_.back());
  open_.pop_back();
  leaf(frame.anchor, frame.extent);
}

void LimitCheck::leaf(YAML::anchor_t anchor, Extent extent) {
  if (anchor != YAML::NullAnchor) {
    if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
    anchors_[anchor] = extent;
  }
  add(extent);
}

void LimitCheck::add(Extent extent) {
  if (open_.empty()) return;
  Open& parent = open_.back();
  ++parent.children;
  parent.extent.nodes += extent.nodes;
  parent.extent.height = std::max(parent.extent.height, extent.height + 1);
}

bool LimitCheck::is_open(YAML::anchor_t anchor) const {
  for (const Open& frame : open_) {
    if (frame.anchor == anchor) return true;
  }
  return false;
}

void LimitCheck::OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) {
  // yaml-cpp registers an anchor when its collection opens, so an alias inside it is the node
  // itself: a tree without end, which every reader would walk until the stack overflows.
  if (is_open(anchor)) {
    throw YamlLimitError(mark, key_path(),
                         "the alias " + alias_name(text_, mark) +
                             " refers to the list or map that contains it (a cycle)");
  }
  const Extent extent = anchor < anchors_.size() ? anchors_[anchor] : Extent{1, 0};
  if (open_.size() + static_cast<std::size_t>(extent.height) >
      static_cast<std::size_t>(kMaxYamlDepth)) {
    too_deep(mark);
  }
  alias_nodes_ += extent.nodes;
  if (alias_nodes_ > kMaxAliasNodes) {
    throw YamlLimitError(mark, key_path(),
                         "aliases expand to more than " + std::to_string(kMaxAliasNodes) +
                             " nodes (here at " + alias_name(text_, mark) +
                             "); write the values out or use fewer levels of aliases");
  }
  add(extent);
}

std::string LimitCheck::key_path() const {
  std::string path;
  for (const Open& frame : open_) {
    if (&frame == &open_.back() && frame.map && frame.children % 2 == 0) break;  // at a key
    if (frame.map) {
      if (frame.children % 2 == 0) continue;  // an enclosing map whose key is a collection
      path += (path.empty() ? "" : ".") + frame.last_scalar;
    } else {
      path += "[" + std::to_string(frame.children) + "]";
    }
  }
  // A path 100 levels deep is no help to read; its start says where.
  constexpr std::size_t kShown = 60;
  return path.size() > kShown ? path.substr(0, kShown) + "..." : path;
}

void LimitCheck::too_deep(const YAML::Mark& mark) const {
  throw YamlLimitError(mark, key_path(),
                       "lists and maps nested more than " + std::to_string(kMaxYamlDepth) +
                           " levels deep (aliases included)");
}

}  // namespace

std::vector<YAML::Node> load_all(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  LimitCheck check(text);
  // Every document consumes at least one token, so a document starting where the previous one
  // started is yaml-cpp's endless loop of empty documents.
  int previous = -1;
  while (parser.HandleNextDocument(check)) {
    if (check.document_start.pos == previous) {
      throw YAML::ParserException(check.document_start,
                                  "unexpected token: it cannot start a value");
    }
    previous = check.document_start.pos;
  }
  return YAML::LoadAll(text);
}

YAML::Node load_value(const std::string& text) {
  std::vector<YAML::Node> documents = load_all(text);
  return documents.empty() ? YAML::Node() : documents.front();
}

bool load_single_document(const std::string& text, DiagnosticSink& sink, YAML::Node& root) {
  const std::vector<YAML::Node> documents = load_all(text);
  if (!documents.empty()) root.reset(documents.front());
  // Content after a `---` would be silently ignored.
  for (std::size_t i = 1; i < documents.size(); ++i) {
    if (documents[i].IsNull()) continue;  // a trailing `---` with nothing after it
    sink.report(documents[i].Mark(), "",
                "a second YAML document (after '---'): a scenario file holds one document");
    return false;
  }
  return true;
}

std::string embedded_description(const std::string& yaml) {
  try {
    const YAML::Node root = load_value(yaml);
    return root["description"] ? root["description"].as<std::string>() : std::string();
  } catch (const YAML::Exception&) {
    return "(invalid YAML)";
  }
}

}  // namespace fleetform::scenario
