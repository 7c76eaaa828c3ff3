// --set FIELD=VALUE: scenario fields overridden by their dotted path (reloc/common/scenario.h).
#include <google/protobuf/text_format.h>

#include <sstream>

#include "located_errors.h"
#include "reloc/common/scenario.h"

namespace reloc {

void ApplySetting(config::Scenario* scenario, const std::string& setting) {
  namespace pb = google::protobuf;
  const std::string what = "--set '" + setting + "'";
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(what + ": want FIELD=VALUE (e.g. relocator.index=TRIANGLE_HASH)");
  }
  const std::string value = setting.substr(eq + 1);
  std::vector<std::string> names;
  std::stringstream path(setting.substr(0, eq));
  for (std::string name; std::getline(path, name, '.');) names.push_back(name);
  // Walk the descriptors: every name but the last a section (a singular message field).
  const pb::Descriptor* section = config::Scenario::descriptor();
  std::vector<const pb::FieldDescriptor*> sections;
  std::string open, close;
  const pb::FieldDescriptor* leaf = nullptr;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const pb::FieldDescriptor* field = section->FindFieldByName(names[k]);
    if (field == nullptr) {
      std::string fields;
      for (int f = 0; f < section->field_count(); ++f) {
        fields += (f == 0 ? "" : ", ") + section->field(f)->name();
      }
      throw ConfigError(what + ": " + section->name() + " has no field '" + names[k] +
                        "' (its fields: " + fields + ")");
    }
    if (k + 1 == names.size()) {
      leaf = field;
      break;
    }
    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE || field->is_repeated()) {
      throw ConfigError(what + ": '" + names[k] + "' is a value, not a section");
    }
    open += field->name() + " { ";
    close += " }";
    sections.push_back(field);
    section = field->message_type();
  }
  // The value as text format, inside its sections, parsed on its own and merged in: a singular
  // field is overwritten, a repeated one cleared first.
  const auto as_text = [&](const std::string& v) {
    if (leaf->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      const bool braced = v.size() >= 2 && v.front() == '{' && v.back() == '}';
      return leaf->name() + " " + (braced ? v : "{ " + v + " }");
    }
    if (leaf->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING &&
        !(v.size() >= 2 && v.front() == '"' && v.back() == '"')) {
      std::string quoted = "\"";
      for (const char c : v) {
        quoted += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
      }
      return leaf->name() + ": " + quoted + "\"";
    }
    return leaf->name() + ": " + v;
  };
  std::string body;
  if (leaf->is_repeated()) {
    std::stringstream items(value);
    for (std::string item; std::getline(items, item, ',');) body += as_text(item) + " ";
  } else {
    body = as_text(value);
  }
  config::Scenario parsed;
  internal::LocatedErrors errors(what);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(open + body + close, &parsed)) {
    throw ConfigError(what + ": not a value of " + section->name() + "." + leaf->name() + ":\n" +
                      errors.str());
  }
  if (leaf->is_repeated()) {  // replaced, not appended to: cleared where it lies first
    pb::Message* target = scenario;
    for (const auto* field : sections)
      target = target->GetReflection()->MutableMessage(target, field);
    target->GetReflection()->ClearField(target, leaf);
  }
  scenario->MergeFrom(parsed);
}

void ApplySettings(config::Scenario* scenario, const std::vector<std::string>& settings) {
  for (const auto& setting : settings) ApplySetting(scenario, setting);
}

config::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& settings) {
  config::Scenario scenario = ReadScenarioFile(path);
  ApplySettings(&scenario, settings);
  CheckScenario(scenario, settings.empty() ? path : path + " (with the --set overrides)");
  return scenario;
}

}  // namespace reloc
