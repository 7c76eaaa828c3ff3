# reloc-eval: the in-process pipeline over change ratios x schemes x seeds (x pair budgets), on
# all cores; per-run results against ground truth.
reloc_executable(reloc_eval_main OUTPUT_NAME reloc-eval SOURCES src/main.cpp src/hypotheses.cpp
                 LIBS reloc::pipeline reloc::evaluation reloc::app)
reloc_no_dds(reloc_eval_main)
