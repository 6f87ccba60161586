#pragma once
// The pages' HTML templates, compiled into the binary from pipeline/*.html
// (cmake/PatchSegEmbedKernels.cmake, patchseg_embed_files).

#include <map>
#include <string>

namespace patchseg::pipeline {

// Every embedded template, keyed by its file name ("result_page.html").
const std::map<std::string, std::string>& page_templates();

}  // namespace patchseg::pipeline
