"""The layering check finds what it names (check_layering.py), on made-up dependency logs."""
import unittest

import check_layering as cl

DEPS = """\
services/x/CMakeFiles/reloc_core.dir/src/a.cpp.o: #deps 3, deps mtime 1 (VALID)
    /work/services/x/src/a.cpp
    /usr/include/c++/12/vector
    /work/common/include/reloc/common/se2.h

services/x/CMakeFiles/reloc_core.dir/src/b.cpp.o: #deps 2, deps mtime 1 (VALID)
    /work/services/x/src/b.cpp
    /usr/include/fastdds/dds/topic/Topic.hpp

services/x/CMakeFiles/reloc_gen.dir/src/c.cpp.o: #deps 1, deps mtime 1 (VALID)
    /work/build/generated/msg/Estimate.h

services/x/CMakeFiles/reloc_node.dir/src/d.cpp.o: #deps 1, deps mtime 1 (VALID)
    /work/common/node/include/reloc/node/participant.h
"""


class CheckLayering(unittest.TestCase):
    def test_a_dds_header_in_a_core_is_found(self):
        found = cl.include_violations(cl.parse_deps(DEPS), ["reloc_core"], [])
        self.assertEqual(found, [("reloc_core", "services/x/CMakeFiles/reloc_core.dir/src/b.cpp.o",
                                  "/usr/include/fastdds/dds/topic/Topic.hpp")])

    def test_a_generated_topic_header_is_found(self):
        found = cl.include_violations(cl.parse_deps(DEPS), ["reloc_gen"], ["/work/build/generated/msg"])
        self.assertEqual(len(found), 1)

    def test_a_node_header_is_found(self):
        self.assertEqual(len(cl.include_violations(cl.parse_deps(DEPS), ["reloc_node"], [])), 1)

    def test_a_target_without_objects_is_not_a_pass(self):
        with self.assertRaises(LookupError):
            cl.include_violations(cl.parse_deps(DEPS), ["reloc_missing"], [])

    def test_linked_dds_libraries_are_found(self):
        out = (" 0x0000000000000001 (NEEDED)             Shared library: [libfastrtps.so.2.9]\n"
               " 0x0000000000000001 (NEEDED)             Shared library: [libstdc++.so.6]\n")
        self.assertEqual(cl.linked_dds(out), ["libfastrtps"])
        self.assertEqual(cl.linked_dds(out.splitlines()[1]), [])


if __name__ == "__main__":
    unittest.main()
