#pragma once
/// \file
/// The objects of the simulated world (issue #19, item 8): the paper's robot classifies the
/// object's class and pose (section 2.2) and learns where each class can be gripped (section
/// 3.1); the world's objects differ in shape, size, label and grippable poses accordingly.

#include <string>
#include <vector>

#include "activesense/sim/scene.hpp"

namespace activesense::sim {

/// Class 1, the default object: a bottle 22 cm tall, 6 cm x 9 cm, a printed label that makes
/// every rotation look different; grippable across its narrow side, at the poses 90 and 270
/// degrees within +-20 (the paper's).
ObjectParameters bottle();

/// Class 2, close to symmetric: a can 12 cm tall, 7.6 cm x 7.0 cm (its rotation shows in its
/// banded label rather than its outline); grippable across its narrower side, at the poses 0 and
/// 180 degrees within +-30 (it fits the jaws from nearly everywhere, the judge prefers the
/// narrow side).
ObjectParameters can();

/// Class 3, with little texture: a flat flask 18 cm tall, 5.6 cm x 10 cm, a plain label; its
/// rotation shows only in its outline and shading, up to a half turn (symmetry 2, which the grip
/// does not mind); grippable across its narrow side, at the poses 90 and 270 degrees within +-15.
ObjectParameters flask();

/// The bottle, the can and the flask, in class order.
std::vector<ObjectParameters> object_catalogue();

/// The catalogue's object called `name`; throws core::InvalidArgument naming the known ones.
ObjectParameters object_named(const std::string& name);

/// The catalogue's names, in class order.
std::vector<std::string> object_names();

}  // namespace activesense::sim
