// Turns the two HELLO messages into the interface description the coupler maps between.
#pragma once

#include "interface_state.hpp"
#include "mpsfem/protocol/message.hpp"

namespace mpsfem::coupler {

struct Interface {
  std::vector<std::string> bodies;  // the structure's body names; point and node body indices refer to these
  InterfacePoints points;
  StructureNodes nodes;
};

// Throws protocol::PeerFailure for the role whose HELLO is at fault, naming the field.
Interface parse_hellos(const protocol::Message& fluid_hello, const protocol::Message& structure_hello);

NodalField nodal_field(const protocol::Reader& reader, const std::string& key, std::size_t nodes);
protocol::FloatArray to_array(const NodalField& field);
protocol::FloatArray to_array(const std::vector<Vec2>& vectors);

}  // namespace mpsfem::coupler
