// The syntax tree of an experiment file: plain structs, every node with its SourceRange.
// The parser builds it; the checker and the formatter read it. Nothing here knows schemas.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "lang/source.h"

namespace srl::lang::ast {

/// A `# ...` comment, text without the leading '#' and trailing newline.
struct Comment {
  std::string text;
  SourceRange range;
};

/// Comments a node carries for the formatter: whole-line comments just before it, and one
/// comment on the same line after it.
struct Comments {
  std::vector<Comment> leading;
  std::optional<Comment> trailing;
};

struct Identifier {
  std::string text;
  SourceRange range;
};

/// A number literal as written (`0.5`, `1e-6`, `30`).
struct Number {
  double value = 0.0;
  std::string text;  // the literal, for the formatter and for integer checks
  SourceRange range;
};

/// A unit after a number: `m`, `N*m*s`, `%`, `iterations`, `rad/s`, `m/s^2`. Factors in
/// order, each with its operator ('*' or '/'; the first factor's op is '*') and exponent.
struct Unit {
  struct Factor {
    char op = '*';
    Identifier name;
    int exponent = 1;  // `s^2`
  };
  std::vector<Factor> factors;
  SourceRange range;
  std::string ToString() const;  // canonical spelling, e.g. "N*m*s", "m/s^2"
};

/// `20 x 20`, `0.5 m`, `3 iterations` or a bare `30`.
struct Quantity {
  Number number;
  std::optional<Unit> unit;
  SourceRange range;
};

/// `20 x 20` (two or more extents, all bare numbers).
struct Dims {
  std::vector<Number> extents;
  SourceRange range;
};

struct String {
  std::string value;  // unescaped
  SourceRange range;
};

/// A bare word used as a value: `true`, `hanging`, `camera` (a reference), `each_iteration`.
struct Symbol {
  std::string text;
  SourceRange range;
};

struct Value;
/// `[a, b, c]`: a list value, or a sweep when the key's schema takes a scalar.
struct List {
  std::vector<Value> items;
  SourceRange range;
};

struct Value {
  std::variant<Quantity, Dims, String, Symbol, List> node;
  SourceRange range() const;
};

/// `key = value` inside a block, or `block.key = value` (a dotted path) in a variant or at
/// the top level, where it overrides a field of an existing block.
struct Entry {
  std::vector<Identifier> path;  // one element for a plain key
  Value value;
  SourceRange range;  // from the first path element to the end of the value
  Comments comments;
  std::string DottedPath() const;  // "encoder.latent"
};

/// `keyword [name [: type]] { entries and nested blocks }`, e.g. `world pendulum { ... }`,
/// `sensor cam : camera { ... }`, `evaluate { ... }`, `variant vae3 { encoder.latent = 3 }`.
/// With a name but no `: type`, the name is the type too (the checker decides).
struct Block {
  Identifier keyword;
  std::optional<Identifier> name;
  std::optional<Identifier> type;
  std::vector<Entry> entries;
  std::vector<Block> blocks;  // nested blocks (inside `variant` only, checked later)
  SourceRange range;          // keyword to closing brace
  Comments comments;
  std::vector<Comment> closing_comments;  // comments before the closing brace
};

/// `include "base.srl"`: a path relative to the including file.
struct Include {
  String path;
  SourceRange range;
  Comments comments;
};

struct File {
  const SourceFile* source = nullptr;
  std::vector<Include> includes;
  std::vector<Entry> entries;  // top-level dotted overrides
  std::vector<Block> blocks;
  std::vector<Comment> closing_comments;  // comments after the last item
};

}  // namespace srl::lang::ast
