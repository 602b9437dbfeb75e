#include "core/io/text_file.hpp"

#include <fstream>
#include <sstream>

namespace stratadem {

std::string read_text_file(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

}  // namespace stratadem
