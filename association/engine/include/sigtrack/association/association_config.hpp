#pragma once
// AssociationSettings from the `association` section of config/association.yaml. Every key is
// optional (the papers' defaults of types.hpp); a value out of range, or settings that contradict
// each other (a delay longer than the short-term memory), is a config::ConfigError naming the
// file, line and key.

#include "sigtrack/association/types.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::association {

AssociationSettings load_association_settings(const config::Section& association);

}  // namespace sigtrack::association
