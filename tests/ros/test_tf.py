"""tf2_msgs/TFMessage is wire-compatible with the real package (same RIHS01 type hash as
rosbags' ROS 2 Jazzy type store computes from the upstream definition), and the frames
carry the config as the thesis defines it."""

from rclpy.qos import QoSProfile
from rosbags.typesys import get_typestore, Stores


def test_tfmessage_type_hash_is_that_of_jazzy(ros_node):
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    node, _ = ros_node
    store = get_typestore(Stores.ROS2_JAZZY)
    for topic, cls, name in (('/tf', TFMessage, 'tf2_msgs/msg/TFMessage'),
                             ('/probe', TransformStamped, 'geometry_msgs/msg/TransformStamped')):
        node.create_publisher(cls, topic, QoSProfile(depth=1))
        (info,) = node.get_publishers_info_by_topic(topic)
        assert info.topic_type == name
        assert str(info.topic_type_hash) == store.hash_rihs01(name)


def test_tf_message_of_the_static_frames(ros_context):
    import numpy as np
    from scipy.spatial.transform import Rotation

    from fixture_nodes.model.config import load_config
    from fixture_nodes.model.frames import static_frames
    from fixture_nodes.ros import seconds_to_stamp
    from fixture_nodes.ros.markers import tf_message

    from conftest import CONFIG_DIR
    config = load_config(CONFIG_DIR / 'deng2006_ch3.yaml')
    msg = tf_message(static_frames(config), seconds_to_stamp(1.5))
    by_child = {t.child_frame_id: t for t in msg.transforms}
    assert set(by_child) == {'dynamometer', 'accelerometer',
                             *(f'contact_{e.name}' for e in config.elements)}
    for e in config.elements:
        t = by_child[f'contact_{e.name}']
        assert t.header.frame_id == 'fixture' and t.header.stamp.sec == 1
        r = t.transform.rotation
        z = Rotation.from_quat([r.x, r.y, r.z, r.w]).as_matrix()[:, 2]
        np.testing.assert_allclose(z, e.normal, atol=1e-12)
        p = t.transform.translation
        np.testing.assert_allclose([p.x, p.y, p.z], e.position)
    a = by_child['accelerometer'].transform.translation
    np.testing.assert_allclose([a.x, a.y, a.z], config.sensors['accelerometer'].position)


def test_scene_markers_are_whole_markers(ros_context):
    """Markers built from the template: every field a fresh Marker has, set as drawn, and
    the markers of one contact independent of another's (a change to one never shows in
    another)."""
    import numpy as np
    from visualization_msgs.msg import Marker

    from fixture_nodes.analysis.scene import ContactView
    from fixture_nodes.ros import seconds_to_stamp
    from fixture_nodes.ros.markers import scene_markers

    views = [ContactView(f'L{i}', 'locator', np.array([0.01 * i, 0.0, 0.0]),
                         np.array([0.0, 0.0, 100.0 * i]), 0.5, 'stick', f'L{i}: reserve')
             for i in range(3)]
    array = scene_markers(views, seconds_to_stamp(12.5), contact_radius=0.003,
                          force_scale=1e-4, tool_position=np.zeros(3),
                          remaining_path=np.zeros((2, 3)))
    assert len(array.markers) == 3 * 3 + 2
    sphere = array.markers[0]
    fresh = Marker(ns='contacts', id=0, type=Marker.SPHERE, action=Marker.ADD)
    fresh.header.stamp, fresh.header.frame_id = seconds_to_stamp(12.5), 'fixture'
    fresh.pose.orientation.w = 1.0
    fresh.scale.x = fresh.scale.y = fresh.scale.z = 0.006
    fresh.color = sphere.color
    assert sphere == fresh
    array.markers[0].pose.position.x = 1.0
    assert array.markers[3].pose.position.x == 0.01 and Marker().pose.position.x == 0.0
    array.markers[1].scale.z = 5.0
    assert array.markers[4].scale.z == 1.2 * 0.003


def test_kept_scene_draws_what_a_fresh_one_does(ros_context):
    """A SceneMarkers kept between draws gives, at every draw, the array a fresh one gives
    for the same input, whatever it drew before: states, forces, texts, the tool and path
    coming and going, setpoints appearing and growing, the radius and the contacts
    changing."""
    import numpy as np

    from fixture_nodes.analysis.scene import ContactView
    from fixture_nodes.ros import seconds_to_stamp
    from fixture_nodes.ros.markers import scene_markers, SceneMarkers

    def views(n, state, force, dx=0.0):
        return [ContactView(f'C{i}', 'clamp', np.array([0.01 * i + dx, 0.0, 0.0]),
                            np.array([0.0, force, 100.0 * i]), 0.5, state, f'C{i}: {state}')
                for i in range(n)]

    draws = [
        (views(3, 'stick', 1.0), dict(contact_radius=0.003, force_scale=1e-4)),
        (views(3, 'unstable', 5.0), dict(contact_radius=0.003, force_scale=2e-4,
                                         tool_position=np.ones(3), tool_diameter=0.02,
                                         remaining_path=np.arange(12.0).reshape(4, 3))),
        (views(3, 'near', 2.0), dict(contact_radius=0.003, force_scale=1e-4,
                                     setpoints={'C1': 900.0}, setpoint_pass=2,
                                     provisional=True)),
        (views(3, 'stick', 3.0), dict(contact_radius=0.005, force_scale=1e-4,
                                      setpoints={'C1': 800.0, 'C2': 700.0}, setpoint_pass=3,
                                      tool_position=np.zeros(3))),
        (views(4, 'unstable', 4.0, dx=0.1), dict(contact_radius=0.005, force_scale=1e-4)),
        (views(3, 'stick', 1.0), dict(contact_radius=0.003, force_scale=1e-4)),
    ]
    kept = SceneMarkers()
    for k, (contacts, options) in enumerate(draws):
        stamp = seconds_to_stamp(10.0 + k)
        drawn = kept.draw(contacts, stamp, **options)
        assert drawn == scene_markers(contacts, stamp, **options), f'draw {k}'
