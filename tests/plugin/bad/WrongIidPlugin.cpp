// A plugin for another host's interface: the idv host must refuse it from its metadata.
#include <QObject>
#include <QtPlugin>

class OtherInterface {
 public:
  virtual ~OtherInterface() = default;
};
Q_DECLARE_INTERFACE(OtherInterface, "org.example.OtherHost/1")

class WrongIidPlugin : public QObject, public OtherInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID "org.example.OtherHost/1" FILE "wrong-iid.json")
  Q_INTERFACES(OtherInterface)
};

#include "WrongIidPlugin.moc"
