// The idv subcommands: each registers its options on the CLI11 app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>

namespace idv::cli {

/// `idv phantom thorax|breast-dce --out DIR ...`
void addPhantomCommand(CLI::App& app);
/// `idv demo [--out DIR] [--seed N]`
void addDemoCommand(CLI::App& app);
/// `idv info PATH [--json] [--keep-phi]`
void addInfoCommand(CLI::App& app);
/// `idv convert PATH [--series UID] --out FILE [--mask]`
void addConvertCommand(CLI::App& app);
/// `idv render SCENE --out image.png [--stats stats.json] [--orbit N]`
void addRenderCommand(CLI::App& app);
/// `idv detect PATH [--series UID] --out findings.json [--prob FILE] [--seg FILE] [--scales ...]`
void addDetectCommand(CLI::App& app);
/// `idv bench [--quick] --out DIR`
void addBenchCommand(CLI::App& app);
/// `idv report`: SR, SEG and HTML report of a reading (ReportCommand.cpp).
void addReportCommand(CLI::App& app);
/// `idv slice`: a slice or thick slab as PNG (SliceCommand.cpp).
void addSliceCommand(CLI::App& app);
/// `idv dce PATH [--mask FILE] [--no-motion-correction] --out DIR` (DceCommand.cpp).
void addDceCommand(CLI::App& app);
/// `idv pacs echo|find|get|send --pacs AET@HOST:PORT` (PacsCommand.cpp; dicom/net).
void addPacsCommand(CLI::App& app);
/// `idv batch MANIFEST --out DIR [--study N]`: detection and a pre-read report per study.
void addBatchCommand(CLI::App& app);

}  // namespace idv::cli
