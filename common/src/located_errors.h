#pragma once
// Protobuf text-format parser messages as "source:line:column: kind: message" (1-based, like
// compilers). Private to common/src (text_proto.cpp, scenario_settings.cpp).

#include <google/protobuf/io/tokenizer.h>

#include <sstream>
#include <string>
#include <utility>

namespace reloc::internal {

class LocatedErrors : public google::protobuf::io::ErrorCollector {
 public:
  explicit LocatedErrors(std::string source) : source_(std::move(source)) {}
  void AddError(int line,
                google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    Add("error", line, column, message);
  }
  void AddWarning(int line,
                  google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    Add("warning", line, column, message);
  }
  std::string str() const { return out_.str(); }

 private:
  void Add(const char* kind, int line, int column, const std::string& message) {
    out_ << source_ << ":" << line + 1 << ":" << column + 1 << ": " << kind << ": " << message
         << "\n";
  }
  std::string source_;
  std::ostringstream out_;
};

}  // namespace reloc::internal
