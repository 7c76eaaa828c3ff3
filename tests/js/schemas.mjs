// Decoders for the schemas the project writes and serves, from the reference implementations:
// OMG IDL + CDR (@foxglove/omgidl-parser, @foxglove/omgidl-serialization) and protobuf from a
// FileDescriptorSet (protobufjs, as Foxglove decodes it); and the comparison of a foxglove.*
// protobuf schema with Foxglove's own definition (@foxglove/schemas), field by field.
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { foxgloveEnumSchemas, foxgloveMessageSchemas, generateProto } from "@foxglove/schemas/internal.js";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

// Foxglove's definition of foxglove.NAME, as a protobufjs type (every message it refers to).
const official = new Map();
function officialType(name) {
  if (!official.has(name)) {
    const root = new protobuf.Root();
    for (const file of ["google/protobuf/timestamp.proto", "google/protobuf/duration.proto"]) {
      root.addJSON(protobuf.common[file].nested);
    }
    const pending = [name];
    const seen = new Set();
    while (pending.length) {
      const n = pending.pop();
      if (seen.has(n) || !foxgloveMessageSchemas[n]) continue;
      seen.add(n);
      const enums = Object.values(foxgloveEnumSchemas).filter((e) => e.parentSchemaName === n);
      const text = generateProto(foxgloveMessageSchemas[n], enums);
      protobuf.parse(text, root, { keepCase: true });
      for (const m of text.matchAll(/import "foxglove\/(\w+)\.proto"/g)) pending.push(m[1]);
    }
    root.resolveAll();
    official.set(name, root.lookupType(`foxglove.${name}`));
  }
  return official.get(name);
}

// Every field of `ours` is Foxglove's field of that name, number and type (recursively); the
// disagreements are pushed onto `errors`.
function compareWithFoxglove(ours, theirs, where, errors, checked = new Set()) {
  if (checked.has(ours.fullName)) return;
  checked.add(ours.fullName);
  for (const field of ours.fieldsArray) {
    const other = theirs.fields[field.name];
    if (!other) {
      errors.push(`${where}: ${ours.fullName}.${field.name} is not a field of Foxglove's`);
      continue;
    }
    if (other.id !== field.id || other.repeated !== field.repeated ||
        other.type.replace(/^.*\./, "") !== field.type.replace(/^.*\./, "")) {
      errors.push(`${where}: ${ours.fullName}.${field.name} = ${field.id} ${field.type}` +
                  ` is Foxglove's ${other.id} ${other.type}`);
    }
    if (field.resolvedType instanceof protobuf.Type && other.resolvedType instanceof protobuf.Type) {
      compareWithFoxglove(field.resolvedType, other.resolvedType, where, errors, checked);
    }
  }
}

// A decoder ({ decode(bytes) -> object }) for a channel, or throws saying why there is none.
// `schemaData` is the schema's bytes (protobuf: a FileDescriptorSet) or text (omgidl). A
// foxglove.* protobuf schema that disagrees with Foxglove's adds to `errors`.
export function makeDecoder({ topic, schemaName, schemaEncoding, schemaData, messageEncoding },
                            errors) {
  if (schemaEncoding === "protobuf" && messageEncoding === "protobuf") {
    const set = descriptor.FileDescriptorSet.decode(schemaData);
    const type = protobuf.Root.fromDescriptor(set).lookupType(schemaName);
    if (schemaName.startsWith("foxglove.")) {
      compareWithFoxglove(type, officialType(schemaName.slice("foxglove.".length)), topic, errors);
    }
    return { decode: (bytes) => type.toObject(type.decode(bytes), { longs: String }) };
  }
  if (schemaEncoding === "omgidl" && messageEncoding === "cdr") {
    const text = typeof schemaData === "string" ? schemaData : new TextDecoder().decode(schemaData);
    const reader = new MessageReader(schemaName, parseIDL(text));
    return { decode: (bytes) => reader.readMessage(bytes) };
  }
  throw new Error(`${topic}: ${schemaEncoding} / ${messageEncoding} is not a pair this checks`);
}
