/// @file
/// @brief The XDMF sidecar (io/xdmf.hpp).
#include "io/xdmf.hpp"

#include <fstream>
#include <string_view>
#include <system_error>

#include "core/error.hpp"
#include "core/text.hpp"
#include "io/snapshot_format.hpp"

namespace sph::io_detail {

namespace fs = std::filesystem;

namespace {

std::string xmlEscape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

} // namespace

std::string xdmfText(const std::string& dir, int dim, int realBytes, const std::vector<SnapshotRecord>& snaps) {
    const std::string realType = "NumberType=\"Float\" Precision=\"" + std::to_string(realBytes) + "\"";
    const std::string intType = "NumberType=\"Int\" Precision=\"8\"";
    auto dataItem = [&](const std::string& indent, const std::string& dims, const std::string& type,
                        const std::string& file, const std::string& dataset) {
        return indent + "<DataItem Dimensions=\"" + dims + "\" " + type + " Format=\"HDF\">" +
               xmlEscape(dir + "/" + file) + ":/" + xmlEscape(dataset) + "</DataItem>\n";
    };

    std::string x;
    x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
    x += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
    x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n";
    x += "  <Domain>\n";
    x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotRecord& s : snaps) {
        const std::string n = std::to_string(s.n);
        const std::string name = s.group.substr(s.group.rfind('/') + 1);
        x += "      <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n";
        x += "        <Time Value=\"" + formatExact(s.time) + "\"/>\n";
        x += "        <Information Name=\"step\" Value=\"" + std::to_string(s.step) + "\"/>\n";
        x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">\n";
        x += dataItem("          ", n, intType, polyvertexName(s.n) + ".h5", polyvertexName(s.n));
        x += "        </Topology>\n";
        x += "        <Geometry GeometryType=\"XYZ\">\n";
        x += dataItem("          ", n + " 3", realType, s.file,
                      dim == 3 ? std::string(field::position) : std::string(kXyzDataset));
        x += "        </Geometry>\n";
        for (const FieldRecord& f : s.fields) {
            if (f.name == field::position) continue; // that is the geometry
            std::string dims = n;
            std::string type = "Scalar";
            if (f.kind == FieldKind::Vector) {
                dims += " " + std::to_string(dim);
                type = dim == 3 ? "Vector" : "Matrix";
            } else if (f.kind == FieldKind::Tensor && dim == 3) {
                dims += " 3 3";
                type = "Tensor";
            } else if (f.kind == FieldKind::Tensor) {
                // Declared flat (N x Dim*Dim) over the N x Dim x Dim dataset: both ParaView readers then see
                // Dim*Dim components per particle (the Xdmf2 reader takes "N Dim Dim" as N*Dim tuples of Dim).
                dims += " " + std::to_string(dim * dim);
                type = "Matrix";
            }
            x += "        <Attribute Name=\"" + xmlEscape(f.name) + "\" AttributeType=\"" + type +
                 "\" Center=\"Node\">\n";
            x += dataItem("          ", dims, realType, s.file, f.name);
            x += "        </Attribute>\n";
        }
        x += "        <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        x += dataItem("          ", n, intType, s.file, kIdDataset);
        x += "        </Attribute>\n";
        x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
    x += "  </Domain>\n";
    x += "</Xdmf>\n";
    return x;
}

void replaceFile(const fs::path& target, const std::string& text) {
    fs::path tmp = target;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out) throw Error("XDMF file '" + target.string() + "': cannot write the temporary '" + tmp.string() + "'");
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error("XDMF file '" + target.string() + "': cannot rename '" + tmp.string() +
                    "' over it: " + ec.message());
    }
}

} // namespace sph::io_detail
