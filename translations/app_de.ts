<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name></name>
    <message>
        <location filename="../app/widgets/export_notice.py" line="41"/>
        <source>Export finished</source>
        <translation>Export fertig</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_notice.py" line="42"/>
        <source>Exported {0} ({1:.1f} MB).</source>
        <translation>{0} exportiert ({1:.1f} MB).</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_notice.py" line="43"/>
        <source>It is in {0}</source>
        <translation>Die Datei liegt in {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_notice.py" line="44"/>
        <source>Show in Folder</source>
        <translation>Im Ordner zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_notice.py" line="46"/>
        <source>Open the folder the export is in</source>
        <translation>Den Ordner des Exports öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_notice.py" line="50"/>
        <source>Close this message</source>
        <translation>Diese Meldung schließen</translation>
    </message>
</context>
<context>
    <name>ActionsDock</name>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="31"/>
        <source>Actions</source>
        <translation>Aktionen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="32"/>
        <source>Show or hide the animation modes and rotation switch</source>
        <translation>Animationsmodi und Rotationsschalter ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="42"/>
        <source>Mode</source>
        <translation>Modus</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="43"/>
        <source>What a drag in the viewports does</source>
        <translation>Was ein Ziehen in den Ansichten bewirkt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="48"/>
        <source>Edit Rig</source>
        <translation>Rig bearbeiten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="49"/>
        <source>Drags edit bones, handles and ranges</source>
        <translation>Ziehen bearbeitet Knochen, Griffe und Bereiche</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="50"/>
        <source>Animation Mode</source>
        <translation>Animationsmodus</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="51"/>
        <source>Moves go to the puppet: drag a part to pose it</source>
        <translation>Bewegungen gehen an die Puppe: ein Teil ziehen, um es zu posieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="52"/>
        <source>Kinematic Animation</source>
        <translation>Kinematische Animation</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="53"/>
        <source>Drag an end effector and the whole chain follows (CCD)</source>
        <translation>Einen Endeffektor ziehen, die ganze Kette folgt (CCD)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="64"/>
        <source>Rotation switch</source>
        <translation>Rotationsschalter</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="65"/>
        <source>The rotation axes of the current effector&apos;s joint</source>
        <translation>Die Drehachsen des Gelenks des aktuellen Effektors</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="71"/>
        <source>Let the joint turn about its {0} axis</source>
        <translation>Das Gelenk um seine {0}-Achse drehen lassen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="76"/>
        <source>Axes</source>
        <translation>Achsen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="77"/>
        <source>Degrees of freedom of the joint</source>
        <translation>Freiheitsgrade des Gelenks</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="79"/>
        <source>DOF</source>
        <translation>FG</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="82"/>
        <source>Working range: the most the joint turns in one solver step</source>
        <translation>Arbeitsbereich: wie weit sich das Gelenk höchstens in einem Löserschritt dreht</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/actions_dock.py" line="88"/>
        <source>Working range</source>
        <translation>Arbeitsbereich</translation>
    </message>
</context>
<context>
    <name>BoneMapDialog</name>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="67"/>
        <source>VMC Bone Map: {0}</source>
        <translation>VMC-Knochenzuordnung: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="69"/>
        <source>While streaming over VMC, each part below drives the humanoid bone chosen for it (/VMC/Ext/Bone/Pos).</source>
        <translation>Beim Senden über VMC bewegt jedes Teil unten den humanoiden Knochen, der ihm zugeordnet ist (/VMC/Ext/Bone/Pos).</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="75"/>
        <source>Puppet part</source>
        <translation>Puppenteil</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="75"/>
        <source>Humanoid bone</source>
        <translation>Humanoider Knochen</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="80"/>
        <source>Puppet parts and the humanoid bones they drive</source>
        <translation>Puppenteile und die humanoiden Knochen, die sie bewegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="88"/>
        <source>(none)</source>
        <translation>(keiner)</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="92"/>
        <source>The humanoid bone {0} drives (none: not sent as a bone)</source>
        <translation>Der humanoide Knochen, den {0} bewegt (keiner: nicht als Knochen gesendet)</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="105"/>
        <source>Keep this map for the puppet</source>
        <translation>Diese Zuordnung für die Puppe übernehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="107"/>
        <source>Close without changing the map</source>
        <translation>Schließen, ohne die Zuordnung zu ändern</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="108"/>
        <source>Clear</source>
        <translation>Leeren</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="110"/>
        <source>Map no part to any bone</source>
        <translation>Kein Teil einem Knochen zuordnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/vmc_bone_map.py" line="125"/>
        <source>Cannot keep this map: {0}</source>
        <translation>Diese Zuordnung kann nicht übernommen werden: {0}</translation>
    </message>
</context>
<context>
    <name>CalibrationWizard</name>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="59"/>
        <source>Guided Calibration</source>
        <translation>Geführte Kalibrierung</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="81"/>
        <source>What to do with the hand now</source>
        <translation>Was die Hand jetzt tun soll</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="90"/>
        <source>Seconds left in this step</source>
        <translation>Verbleibende Sekunden dieses Schritts</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="100"/>
        <source>The bar beside: this finger&apos;s bend</source>
        <translation>Der Balken daneben: die Beugung dieses Fingers</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="103"/>
        <source>This finger&apos;s bend as the glove reads it now</source>
        <translation>Die Beugung dieses Fingers, wie der Handschuh sie gerade misst</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="112"/>
        <source>How the last step went</source>
        <translation>Wie der letzte Schritt gelungen ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="116"/>
        <source>Start</source>
        <translation>Start</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="119"/>
        <source>Begin: open the hand wide when the countdown runs</source>
        <translation>Beginnen: die Hand weit öffnen, sobald der Countdown läuft</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="121"/>
        <source>Again</source>
        <translation>Noch einmal</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="123"/>
        <source>Repeat the step that did not work</source>
        <translation>Den misslungenen Schritt wiederholen</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="125"/>
        <location filename="../app/widgets/calibration_wizard.py" line="162"/>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="127"/>
        <source>Stop; what was not finished changes nothing</source>
        <translation>Aufhören; was nicht fertig wurde, ändert nichts</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="143"/>
        <source>Put on the glove and press Start. Three steps follow, {0:.0f} seconds each: open the hand, make a fist, rest.</source>
        <translation>Ziehen Sie den Handschuh an und drücken Sie Start. Drei Schritte folgen, je {0:.0f} Sekunden: Hand öffnen, Faust machen, ruhen.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="146"/>
        <source>1 / 3 · Open your hand wide, fingers stretched</source>
        <translation>1 / 3 · Öffnen Sie die Hand weit, Finger gestreckt</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="147"/>
        <source>2 / 3 · Make a tight fist</source>
        <translation>2 / 3 · Machen Sie eine feste Faust</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="148"/>
        <source>3 / 3 · Relax the hand inside the puppet and hold still</source>
        <translation>3 / 3 · Entspannen Sie die Hand in der Puppe und halten Sie still</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="149"/>
        <source>Calibrated.</source>
        <translation>Kalibriert.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="155"/>
        <source>Connect a glove in the Data Glove dock first.</source>
        <translation>Verbinden Sie zuerst einen Handschuh im Fenster Datenhandschuh.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="161"/>
        <source>Close</source>
        <translation>Schließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="205"/>
        <source>{0} s</source>
        <translation>{0} s</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="256"/>
        <source>The hand hardly moved: {0} of 5 fingers changed by {1:.0%} or more (the most: {2:.0%}). Open the hand wide and close it fully, then press Again.</source>
        <translation>Die Hand hat sich kaum bewegt: {0} von 5 Fingern änderten sich um {1:.0%} oder mehr (höchstens {2:.0%}). Öffnen Sie die Hand weit und schließen Sie sie ganz, dann drücken Sie Noch einmal.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="260"/>
        <source>Range captured: {0} of 5 fingers moved.</source>
        <translation>Bereich aufgenommen: {0} von 5 Fingern haben sich bewegt.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="267"/>
        <source>No glove readings arrived during the rest pose.</source>
        <translation>Während der Ruhelage kamen keine Werte vom Handschuh.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="269"/>
        <source>The hand moved during the rest pose (by {0:.0%}): hold it still, then press Again.</source>
        <translation>Die Hand hat sich in der Ruhelage bewegt (um {0:.0%}): halten Sie sie still, dann drücken Sie Noch einmal.</translation>
    </message>
    <message>
        <location filename="../app/widgets/calibration_wizard.py" line="282"/>
        <source>Rest pose and range captured; the puppet follows your hand from this pose.</source>
        <translation>Ruhelage und Bereich aufgenommen; die Puppe folgt Ihrer Hand ab dieser Haltung.</translation>
    </message>
</context>
<context>
    <name>ConnectionMatrixDock</name>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="65"/>
        <source>Connection Matrix</source>
        <translation>Verbindungsmatrix</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="66"/>
        <source>Show or hide which finger drives which element</source>
        <translation>Anzeigen oder ausblenden, welcher Finger welches Element bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="74"/>
        <source>Thumb</source>
        <translation>Daumen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="74"/>
        <source>Index</source>
        <translation>Zeigefinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="74"/>
        <source>Middle</source>
        <translation>Mittelfinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="74"/>
        <source>Ring</source>
        <translation>Ringfinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="75"/>
        <source>Pinky</source>
        <translation>Kleiner Finger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="79"/>
        <source>Absolute</source>
        <translation>Absolut</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="80"/>
        <source>Relative</source>
        <translation>Relativ</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="81"/>
        <source>Rate</source>
        <translation>Geschwindigkeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="84"/>
        <source>Hand model</source>
        <translation>Handmodell</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="85"/>
        <source>How the glove drives the puppet</source>
        <translation>Wie der Handschuh die Puppe bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="89"/>
        <source>Hand in the puppet</source>
        <translation>Hand in der Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="90"/>
        <source>Each finger rotates its element about the rotation point (THESIS 6.2.2)</source>
        <translation>Jeder Finger dreht sein Element um den Drehpunkt (Arbeit 6.2.2)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="93"/>
        <source>Glove as multi-mouse</source>
        <translation>Handschuh als Mehrfachmaus</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="94"/>
        <source>Each fingertip drags an end effector solved by CCD (THESIS 6.2.1)</source>
        <translation>Jede Fingerspitze zieht einen per CCD gelösten Endeffektor (Arbeit 6.2.1)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="104"/>
        <source>Fingers (rows) and the elements they drive</source>
        <translation>Finger (Zeilen) und die Elemente, die sie bewegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="107"/>
        <source>Active</source>
        <translation>Aktiv</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="107"/>
        <source>Element</source>
        <translation>Element</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="107"/>
        <source>Gain</source>
        <translation>Verstärkung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="107"/>
        <source>Invert</source>
        <translation>Umkehren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="108"/>
        <source>Mode</source>
        <translation>Modus</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="119"/>
        <source>{0} drives its element</source>
        <translation>{0} bewegt sein Element</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="123"/>
        <source>The link of a connection the {0} drives</source>
        <translation>Das Gelenk einer Verbindung, das der {0} bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="127"/>
        <source>How strongly the {0} drives it</source>
        <translation>Wie stark der {0} es bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="135"/>
        <source>Bending the {0} moves the element the other way</source>
        <translation>Beugen des {0} bewegt das Element in die andere Richtung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="140"/>
        <source>How the {0}&apos;s bend drives the element</source>
        <translation>Wie die Beugung des {0} das Element bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="155"/>
        <source>Rotation point</source>
        <translation>Drehpunkt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="156"/>
        <source>The wrist of the virtual hand inside the puppet</source>
        <translation>Das Handgelenk der virtuellen Hand in der Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="162"/>
        <source>{0} of the rotation point</source>
        <translation>{0} des Drehpunkts</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="179"/>
        <source>Hand in the puppet: motion</source>
        <translation>Hand in der Puppe: Bewegung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="181"/>
        <source>How the hand moves the parts its fingers drive (saved with the puppet)</source>
        <translation>Wie die Hand die Teile bewegt, die ihre Finger steuern (mit der Puppe gespeichert)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="185"/>
        <source>Yaw gain</source>
        <translation>Gierverstärkung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="186"/>
        <source>Turning the hand (yaw) turns the driven parts about the wrist by this many times the hand&apos;s turn: yaw as a second DOF (0: off)</source>
        <translation>Dreht sich die Hand (Gieren), drehen sich die gesteuerten Teile um das Handgelenk um so viel mal die Drehung der Hand: Gieren als zweiter Freiheitsgrad (0: aus)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="188"/>
        <source>Smoothing σ</source>
        <translation>Glättung σ</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="189"/>
        <source>Eq. 6.1: a finger&apos;s turn reaches the points of its connection by exp(−d/σ), d = distance to its fingertip, in puppet units; smaller is more local (Automatic: 0.35 × the mean distance from the rotation point to the fingertips)</source>
        <translation>Gl. 6.1: die Drehung eines Fingers erreicht die Punkte seiner Verbindung mit exp(−d/σ), d = Abstand zu seiner Fingerspitze, in Puppeneinheiten; kleiner wirkt örtlicher (Automatisch: 0,35 × mittlerer Abstand vom Drehpunkt zu den Fingerspitzen)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="193"/>
        <source>Latex resistance</source>
        <translation>Latexwiderstand</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="194"/>
        <source>How much the latex resists opening further: the damping time at full deflection (0: none)</source>
        <translation>Wie stark das Latex weiterem Öffnen widersteht: die Dämpfungszeit bei vollem Ausschlag (0: keiner)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="196"/>
        <source>Bend rate</source>
        <translation>Beugungstempo</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="197"/>
        <source>How much a fast finger speeds its part up: fast fingers, fast mouth (0: the part always glides at the same speed)</source>
        <translation>Wie stark ein schneller Finger sein Teil beschleunigt: schnelle Finger, schnelles Maul (0: das Teil gleitet immer gleich schnell)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="210"/>
        <source>Automatic</source>
        <translation>Automatisch</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="230"/>
        <source>— nothing —</source>
        <translation>— nichts —</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="233"/>
        <source>Connection {0}</source>
        <translation>Verbindung {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/connection_matrix_dock.py" line="235"/>
        <source>{0}: link {1}</source>
        <translation>{0}: Gelenk {1}</translation>
    </message>
</context>
<context>
    <name>DataGloveDock</name>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="79"/>
        <source>Data Glove</source>
        <translation>Datenhandschuh</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="80"/>
        <source>Show or hide the glove, its calibration and live bends</source>
        <translation>Handschuh, Kalibrierung und Live-Beugungen ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="90"/>
        <source>Device</source>
        <translation>Gerät</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="91"/>
        <source>The glove the studio reads</source>
        <translation>Der Handschuh, den das Studio liest</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="94"/>
        <source>Gloves found on this computer</source>
        <translation>Auf diesem Rechner gefundene Handschuhe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="101"/>
        <source>Rescan</source>
        <translation>Neu suchen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="102"/>
        <source>Look again for plugged-in gloves</source>
        <translation>Erneut nach angeschlossenen Handschuhen suchen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="105"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="533"/>
        <source>Connect</source>
        <translation>Verbinden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="106"/>
        <source>Start reading the chosen glove</source>
        <translation>Den gewählten Handschuh lesen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="110"/>
        <source>Video…</source>
        <translation>Video…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="111"/>
        <source>Perform from a video or a photo of your hand, tracked as by a webcam</source>
        <translation>Mit einem Video oder Foto Ihrer Hand spielen, verfolgt wie von einer Webcam</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="115"/>
        <source>Whether samples are arriving from the glove</source>
        <translation>Ob Messwerte vom Handschuh ankommen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="134"/>
        <source>Glove Fingers</source>
        <translation>Handschuhfinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="135"/>
        <source>Show a live bar per finger: raw and calibrated bend, rest and range</source>
        <translation>Einen Live-Balken pro Finger zeigen: rohe und kalibrierte Beugung, Ruhelage und Bereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="144"/>
        <source>Calibration</source>
        <translation>Kalibrierung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="145"/>
        <source>Rest pose and range of this wearer&apos;s fingers</source>
        <translation>Ruhelage und Bereich der Finger dieser Trägerin oder dieses Trägers</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="148"/>
        <source>Guided Calibration…</source>
        <translation>Geführte Kalibrierung…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="149"/>
        <source>Step by step with a countdown: open hand, fist, rest; checks that the hand really moved</source>
        <translation>Schritt für Schritt mit Countdown: offene Hand, Faust, Ruhe; prüft, ob sich die Hand wirklich bewegt hat</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="157"/>
        <source>Capture Rest</source>
        <translation>Ruhelage aufnehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="158"/>
        <source>Relax the hand inside the puppet, then click: motion from here drives it</source>
        <translation>Die Hand in der Puppe entspannen, dann klicken: Bewegung von hier aus steuert sie</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="162"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="626"/>
        <source>Capture Range</source>
        <translation>Bereich aufnehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="163"/>
        <source>Click, open and close the hand fully a few times, click again</source>
        <translation>Klicken, die Hand einige Male ganz öffnen und schließen, erneut klicken</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="171"/>
        <source>Filter</source>
        <translation>Filter</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="172"/>
        <source>One Euro filter: less jitter at rest, little lag in motion</source>
        <translation>One-Euro-Filter: weniger Zittern in Ruhe, wenig Verzögerung in Bewegung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="175"/>
        <source>Smooth the bends</source>
        <translation>Beugungen glätten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="176"/>
        <source>Filter the glove&apos;s jitter (adds a little lag)</source>
        <translation>Das Zittern des Handschuhs filtern (verzögert etwas)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="180"/>
        <source>Lower = steadier at rest but more lag</source>
        <translation>Niedriger = ruhiger im Stillstand, aber mehr Verzögerung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="184"/>
        <source> Hz</source>
        <translation> Hz</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="187"/>
        <source>Higher = less lag when the fingers move fast</source>
        <translation>Höher = weniger Verzögerung bei schnellen Fingerbewegungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="193"/>
        <source>The most lag the filter adds (with the hand still)</source>
        <translation>Die größte Verzögerung, die der Filter hinzufügt (bei ruhiger Hand)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="196"/>
        <source>Minimum cutoff</source>
        <translation>Minimale Grenzfrequenz</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="197"/>
        <source>Speed coefficient</source>
        <translation>Geschwindigkeitskoeffizient</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="198"/>
        <source>Adds lag</source>
        <translation>Verzögerung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="204"/>
        <source>Profiles</source>
        <translation>Profile</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="205"/>
        <source>Calibrations kept per glove</source>
        <translation>Pro Handschuh gespeicherte Kalibrierungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="208"/>
        <source>Save</source>
        <translation>Speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="209"/>
        <source>Keep this calibration for this glove</source>
        <translation>Diese Kalibrierung für diesen Handschuh speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="210"/>
        <source>Load</source>
        <translation>Laden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="211"/>
        <source>Use the calibration kept for this glove</source>
        <translation>Die für diesen Handschuh gespeicherte Kalibrierung verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="212"/>
        <source>Import…</source>
        <translation>Importieren…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="213"/>
        <source>Read a calibration from a file</source>
        <translation>Eine Kalibrierung aus einer Datei lesen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="214"/>
        <source>Export…</source>
        <translation>Exportieren…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="215"/>
        <source>Write this calibration to a file</source>
        <translation>Diese Kalibrierung in eine Datei schreiben</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="229"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="428"/>
        <source>Camera</source>
        <translation>Kamera</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="231"/>
        <source>What the hand tracker sees: the driving hand green, others grey</source>
        <translation>Was die Handverfolgung sieht: die steuernde Hand grün, andere grau</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="234"/>
        <source>Live camera picture with the tracked hand drawn in</source>
        <translation>Live-Kamerabild mit der verfolgten Hand eingezeichnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="240"/>
        <source>Which hand drives and how sure the tracker is</source>
        <translation>Welche Hand steuert und wie sicher die Verfolgung ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="266"/>
        <source>Waiting for the camera…</source>
        <translation>Warte auf die Kamera…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="293"/>
        <source>left hand</source>
        <translation>linke Hand</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="293"/>
        <source>right hand</source>
        <translation>rechte Hand</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="294"/>
        <source>{0}, {1:.0%} sure · {2} in view</source>
        <translation>{0}, {1:.0%} sicher · {2} im Bild</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="297"/>
        <source>No hand in view</source>
        <translation>Keine Hand im Bild</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="307"/>
        <source>Grey: filtered glove bend · green: calibrated · line: rest pose · frame: captured range</source>
        <translation>Grau: gefilterte Beugung · grün: kalibriert · Strich: Ruhelage · Rahmen: aufgenommener Bereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="335"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="387"/>
        <source>Thumb</source>
        <translation>Daumen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="335"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="387"/>
        <source>Index</source>
        <translation>Zeigefinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="335"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="387"/>
        <source>Middle</source>
        <translation>Mittelfinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="335"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="387"/>
        <source>Ring</source>
        <translation>Ringfinger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="336"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="388"/>
        <source>Pinky</source>
        <translation>Kleiner Finger</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="347"/>
        <source>The bar beside: this finger&apos;s bend</source>
        <translation>Der Balken daneben: die Beugung dieses Fingers</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="364"/>
        <source>UDP port</source>
        <translation>UDP-Port</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="366"/>
        <source>The UDP port OSC / VMC senders send to</source>
        <translation>Der UDP-Port, an den OSC-/VMC-Sender senden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="371"/>
        <source>Listen on all interfaces</source>
        <translation>Auf allen Netzwerkschnittstellen empfangen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="372"/>
        <source>Also take packets from other devices on the network (a phone, a second computer); off: only programs on this computer can send</source>
        <translation>Auch Pakete von anderen Geräten im Netzwerk annehmen (ein Telefon, ein zweiter Computer); aus: nur Programme auf diesem Computer können senden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="392"/>
        <source>Learn: click, then move the MIDI control that should drive this finger</source>
        <translation>Lernen: klicken, dann den MIDI-Regler bewegen, der diesen Finger steuern soll</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="398"/>
        <source>Choose each finger&apos;s control by moving it</source>
        <translation>Den Regler jedes Fingers durch Bewegen wählen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="400"/>
        <source>Which MIDI control drives which finger</source>
        <translation>Welcher MIDI-Regler welchen Finger steuert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="414"/>
        <source>talk</source>
        <translation>Sprechen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="414"/>
        <source>open-close</source>
        <translation>Öffnen-Schließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="415"/>
        <source>wave</source>
        <translation>Welle</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="415"/>
        <source>idle</source>
        <translation>Ruhe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="416"/>
        <source>sliders</source>
        <translation>Schieberegler</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="417"/>
        <source>Simulated glove ({0})</source>
        <translation>Simulierter Handschuh ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="420"/>
        <source>all interfaces</source>
        <translation>alle Schnittstellen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="422"/>
        <source>OSC / VMC on UDP port {0} ({1})</source>
        <translation>OSC / VMC auf UDP-Port {0} ({1})</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="425"/>
        <source>Camera hand tracking — install: {0}</source>
        <translation>Kamera-Handverfolgung — installieren: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="427"/>
        <source>{0} (hand tracking)</source>
        <translation>{0} (Handverfolgung)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="465"/>
        <source>Move the control you want for the {0}…</source>
        <translation>Bewegen Sie den gewünschten Regler für den {0}…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="479"/>
        <source>{0} follows control {1}</source>
        <translation>{0} folgt Regler {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="511"/>
        <source>Perform from a Video</source>
        <translation>Mit einem Video spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="512"/>
        <source>Videos and photos ({0})</source>
        <translation>Videos und Fotos ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="533"/>
        <source>Disconnect</source>
        <translation>Trennen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="544"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="683"/>
        <source>Damaged glove profile</source>
        <translation>Beschädigtes Handschuhprofil</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="572"/>
        <source>Not connected</source>
        <translation>Nicht verbunden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="573"/>
        <source>Connected, waiting for samples</source>
        <translation>Verbunden, warte auf Messwerte</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="574"/>
        <source>Live</source>
        <translation>Live</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="575"/>
        <source>Lost — plug the glove back in</source>
        <translation>Verloren — Handschuh wieder anschließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="576"/>
        <source>Video ended</source>
        <translation>Video zu Ende</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="577"/>
        <source>Take finished</source>
        <translation>Aufnahme zu Ende</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="578"/>
        <source>Cannot be opened</source>
        <translation>Kann nicht geöffnet werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="602"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="651"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="658"/>
        <source>{0:.0f} ms</source>
        <translation>{0:.0f} ms</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="616"/>
        <source>Rest pose not captured</source>
        <translation>Ruhelage nicht aufgenommen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="623"/>
        <source>Stop Range</source>
        <translation>Bereich beenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="674"/>
        <source>Profile not saved</source>
        <translation>Profil nicht gespeichert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="686"/>
        <source>No profile</source>
        <translation>Kein Profil</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="687"/>
        <source>No calibration has been saved for this glove yet.</source>
        <translation>Für diesen Handschuh wurde noch keine Kalibrierung gespeichert.</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="696"/>
        <source>Import Glove Profile</source>
        <translation>Handschuhprofil importieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="697"/>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="715"/>
        <source>Glove profiles (*.json)</source>
        <translation>Handschuhprofile (*.json)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="703"/>
        <source>Cannot import profile</source>
        <translation>Profil kann nicht importiert werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="713"/>
        <source>Export Glove Profile</source>
        <translation>Handschuhprofil exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/data_glove_dock.py" line="721"/>
        <source>Cannot export profile</source>
        <translation>Profil kann nicht exportiert werden</translation>
    </message>
</context>
<context>
    <name>EditCommand</name>
    <message>
        <location filename="../app/widgets/undo.py" line="17"/>
        <source>New bone</source>
        <translation>Neuer Knochen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="18"/>
        <source>New box</source>
        <translation>Neuer Quader</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="19"/>
        <source>Link bones</source>
        <translation>Knochen verbinden</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="20"/>
        <source>Delete bone</source>
        <translation>Knochen löschen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="21"/>
        <source>Delete box</source>
        <translation>Quader löschen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="22"/>
        <source>Delete link</source>
        <translation>Gelenk löschen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="23"/>
        <source>Cut</source>
        <translation>Schneiden</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="24"/>
        <source>Move effector</source>
        <translation>Effektor bewegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="25"/>
        <source>Rotate link</source>
        <translation>Gelenk drehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="26"/>
        <source>Resize influence region</source>
        <translation>Einflussbereich ändern</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="27"/>
        <source>Change link range</source>
        <translation>Gelenkbereich ändern</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="28"/>
        <source>Orient link cone</source>
        <translation>Gelenkkegel ausrichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="29"/>
        <source>Open link cone</source>
        <translation>Gelenkkegel öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="30"/>
        <source>Move magnet</source>
        <translation>Magnet verschieben</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="31"/>
        <source>Place rotation point</source>
        <translation>Drehpunkt setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="32"/>
        <source>Move rotation point</source>
        <translation>Drehpunkt verschieben</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="33"/>
        <source>Connect finger</source>
        <translation>Finger verbinden</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="34"/>
        <source>Switch rotation axis</source>
        <translation>Drehachse umschalten</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="35"/>
        <source>Set working range</source>
        <translation>Arbeitsbereich setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="36"/>
        <source>Set end effector</source>
        <translation>Endeffektor setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="37"/>
        <source>Set link type</source>
        <translation>Gelenkart setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="38"/>
        <source>Apply constraints</source>
        <translation>Einschränkungen anwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="39"/>
        <source>Change link stiffness</source>
        <translation>Gelenksteifigkeit ändern</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="40"/>
        <source>Reset skin parameters</source>
        <translation>Hautparameter zurücksetzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="42"/>
        <source>Set translation range</source>
        <translation>Verschiebebereich setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="43"/>
        <source>Add cone limit</source>
        <translation>Kegelgrenze hinzufügen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="44"/>
        <source>Remove cone limit</source>
        <translation>Kegelgrenze entfernen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="45"/>
        <source>Set cone angle</source>
        <translation>Kegelwinkel setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="46"/>
        <source>Turn cone axis</source>
        <translation>Kegelachse drehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="47"/>
        <source>Aim cone axis</source>
        <translation>Kegelachse ausrichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="48"/>
        <source>Set twist range</source>
        <translation>Verdrehbereich setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="49"/>
        <source>Set region exponent</source>
        <translation>Bereichsexponent setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="50"/>
        <source>Turn influence region</source>
        <translation>Einflussbereich drehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="51"/>
        <source>Add motion stoppers</source>
        <translation>Bewegungsstopper hinzufügen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="52"/>
        <source>Remove motion stoppers</source>
        <translation>Bewegungsstopper entfernen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="53"/>
        <source>Set magnet stopper</source>
        <translation>Magnetstopper setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="54"/>
        <source>Set magnet strength</source>
        <translation>Magnetstärke setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="55"/>
        <source>Set magnet reach</source>
        <translation>Magnetreichweite setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="56"/>
        <source>Copy motion stoppers</source>
        <translation>Bewegungsstopper übertragen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="58"/>
        <source>Set yaw gain</source>
        <translation>Gierverstärkung setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="59"/>
        <source>Set smoothing sigma</source>
        <translation>Glättung Sigma setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="60"/>
        <source>Set latex resistance</source>
        <translation>Latexwiderstand setzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/undo.py" line="61"/>
        <source>Set bend rate</source>
        <translation>Beugungstempo setzen</translation>
    </message>
</context>
<context>
    <name>EditorTools</name>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="188"/>
        <source>New nodes go on the inner layer under the cursor</source>
        <translation>Neue Knoten kommen auf die innere Schicht unter dem Mauszeiger</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="190"/>
        <source>New nodes go halfway between where the view ray enters and leaves the mesh</source>
        <translation>Neue Knoten kommen in die Mitte zwischen Ein- und Austritt des Sichtstrahls aus dem Netz</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="252"/>
        <source>{0} off the mesh, on the middle plane</source>
        <translation>{0} neben dem Netz, auf der mittleren Ebene</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="255"/>
        <source>{0} on the inner layer, {1:.3g} deep of {2:.3g}</source>
        <translation>{0} auf der inneren Schicht, {1:.3g} tief von {2:.3g}</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="259"/>
        <source>{0} halfway in, {1:.3g} deep of {2:.3g}</source>
        <translation>{0} halb hinein, {1:.3g} tief von {2:.3g}</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="352"/>
        <source>tail on {0}&apos;s node</source>
        <translation>Anfang am Knoten von {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="832"/>
        <source>The chain cannot follow: {0}</source>
        <translation>Die Kette kann nicht folgen: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="905"/>
        <source>Drag from the tail to the end to draw a bone</source>
        <translation>Vom Anfang zum Ende ziehen, um einen Knochen zu zeichnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="919"/>
        <source>Drag across the part to span a box</source>
        <translation>Über das Teil ziehen, um eine Box aufzuspannen</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="1036"/>
        <source>Shift+click a node or box of the second part to link them</source>
        <translation>Umschalt+Klick auf einen Knoten oder Quader des zweiten Teils verbindet sie</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="1084"/>
        <source>These parts are already in the same chain</source>
        <translation>Diese Teile sind schon in derselben Kette</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_tools.py" line="1088"/>
        <source>That part already hangs from another; a part has one parent</source>
        <translation>Dieses Teil hängt schon an einem anderen; ein Teil hat nur ein Elternteil</translation>
    </message>
</context>
<context>
    <name>ExportDialog</name>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="58"/>
        <source>Export “{0}”</source>
        <translation>„{0}“ exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="62"/>
        <source>glTF binary (.glb): skin and rig</source>
        <translation>glTF binär (.glb): Haut und Rig</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="63"/>
        <source>BVH motion (.bvh): the rig&apos;s chains</source>
        <translation>BVH-Bewegung (.bvh): die Ketten des Rigs</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="64"/>
        <source>MP4 video (.mp4)</source>
        <translation>MP4-Video (.mp4)</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="65"/>
        <source>PNG sequence (a folder of images)</source>
        <translation>PNG-Sequenz (ein Ordner mit Bildern)</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="67"/>
        <source>What to write: a 3D file or rendered images</source>
        <translation>Was geschrieben wird: eine 3D-Datei oder gerenderte Bilder</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="69"/>
        <source>Format</source>
        <translation>Format</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="73"/>
        <source>The file (or, for PNG, the folder) to write</source>
        <translation>Die Datei (bei PNG der Ordner), die geschrieben wird</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="74"/>
        <source>Browse…</source>
        <translation>Durchsuchen…</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="76"/>
        <source>Choose the file to write</source>
        <translation>Die Zieldatei wählen</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="80"/>
        <source>File</source>
        <translation>Datei</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="86"/>
        <source> fps</source>
        <translation> B/s</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="87"/>
        <source>Frames per second written (the skin is still simulated at the performance rate)</source>
        <translation>Geschriebene Bilder pro Sekunde (die Haut wird weiterhin mit der Rate der Performance simuliert)</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="89"/>
        <source>Frame rate</source>
        <translation>Bildrate</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="92"/>
        <source>Video width in pixels</source>
        <translation>Videobreite in Pixeln</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="93"/>
        <source>Video height in pixels</source>
        <translation>Videohöhe in Pixeln</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="102"/>
        <source>Size (video)</source>
        <translation>Größe (Video)</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="103"/>
        <source>Smooth edges</source>
        <translation>Glatte Kanten</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="107"/>
        <source>Smooth the puppet&apos;s outline and the floor lines (4x multisampling, as the main view draws them). Off renders about three times faster without a graphics card, with stepped edges.</source>
        <translation>Glättet den Umriss der Puppe und die Bodenlinien (4-fach-Multisampling, wie in der Hauptansicht). Aus rendert ohne Grafikkarte etwa dreimal schneller, mit stufigen Kanten.</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="113"/>
        <source>Export</source>
        <translation>Exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="135"/>
        <source>Export To</source>
        <translation>Exportieren nach</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="136"/>
        <source>{0} files (*{1})</source>
        <translation>{0}-Dateien (*{1})</translation>
    </message>
</context>
<context>
    <name>ExpressionsDock</name>
    <message>
        <location filename="../app/widgets/docks/expressions_dock.py" line="21"/>
        <source>Expressions</source>
        <translation>Ausdrücke</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/expressions_dock.py" line="22"/>
        <source>Show or hide the palette of mouth expressions</source>
        <translation>Die Palette der Mundausdrücke ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/expressions_dock.py" line="27"/>
        <source>Live Glove</source>
        <translation>Live-Handschuh</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/expressions_dock.py" line="28"/>
        <source>Release the expression: the glove drives the mouth again</source>
        <translation>Ausdruck lösen: der Handschuh steuert den Mund wieder</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/expressions_dock.py" line="48"/>
        <source>Call up the “{0}” mouth (finger bends {1})</source>
        <translation>Den Mund „{0}“ aufrufen (Fingerbeugungen {1})</translation>
    </message>
</context>
<context>
    <name>InnerLayerDialog</name>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="30"/>
        <source>Inner Layer</source>
        <translation>Innere Schicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="41"/>
        <source>About how many inner points the reduced model has: more follow the shape more closely, fewer make the skin cheaper (never more than the hull&apos;s vertices)</source>
        <translation>Etwa wie viele innere Punkte das reduzierte Modell hat: mehr folgen der Form genauer, weniger machen die Haut günstiger (nie mehr als die Eckpunkte der Hülle)</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="43"/>
        <source>Density (points)</source>
        <translation>Dichte (Punkte)</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="52"/>
        <source>How far the inner points sit from the hull toward its middle: 0 on the hull, 1 on the medial surface</source>
        <translation>Wie weit die inneren Punkte von der Hülle zur Mitte hin liegen: 0 auf der Hülle, 1 auf der Mittelfläche</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="54"/>
        <source>Inset</source>
        <translation>Einzug</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="58"/>
        <source>The inner layer the puppet has now</source>
        <translation>Die innere Schicht, die die Puppe jetzt hat</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="61"/>
        <source>Rebuild</source>
        <translation>Neu aufbauen</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="65"/>
        <source>Build the inner layer again with these settings and cut the cut bones and boxes again (one undo step)</source>
        <translation>Die innere Schicht mit diesen Einstellungen neu aufbauen und die geschnittenen Knochen und Boxen erneut schneiden (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="69"/>
        <source>Close without rebuilding</source>
        <translation>Schließen, ohne neu aufzubauen</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="77"/>
        <source>The puppet has no hull yet.</source>
        <translation>Die Puppe hat noch keine Hülle.</translation>
    </message>
    <message>
        <location filename="../app/widgets/inner_layer_dialog.py" line="80"/>
        <source>Now: {0} inner points for {1} hull vertices.</source>
        <translation>Jetzt: {0} innere Punkte für {1} Eckpunkte der Hülle.</translation>
    </message>
</context>
<context>
    <name>LinkOptionsDock</name>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="191"/>
        <source>Link Options</source>
        <translation>Gelenkoptionen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="192"/>
        <source>Show or hide the options of the selected link</source>
        <translation>Die Optionen des gewählten Gelenks ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="204"/>
        <source>The link these options apply to</source>
        <translation>Das Gelenk, für das diese Optionen gelten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="208"/>
        <source>Endeffector</source>
        <translation>Endeffektor</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="209"/>
        <source>Make the link&apos;s child an end effector that can be dragged (drawn as a torus)</source>
        <translation>Das Kindelement des Gelenks zu einem ziehbaren Endeffektor machen (als Torus gezeichnet)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="214"/>
        <source>Keep end direction</source>
        <translation>Endrichtung halten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="215"/>
        <source>While the link&apos;s child is dragged as an effector, or held as its chain&apos;s fixed end, it keeps its direction as well as its position</source>
        <translation>Während das Kind des Links als Effektor gezogen oder als festes Ende seiner Kette gehalten wird, behält es seine Richtung ebenso wie seine Position</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="221"/>
        <source>Link type</source>
        <translation>Gelenkart</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="222"/>
        <source>How the joint may move</source>
        <translation>Wie sich das Gelenk bewegen darf</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="227"/>
        <source>Rotation link</source>
        <translation>Drehgelenk</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="227"/>
        <source>The joint rotates</source>
        <translation>Das Gelenk dreht sich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="228"/>
        <source>Translation link</source>
        <translation>Schubgelenk</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="229"/>
        <source>The joint slides along its bone</source>
        <translation>Das Gelenk gleitet entlang seines Knochens</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="230"/>
        <source>Lock link</source>
        <translation>Festes Gelenk</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="230"/>
        <source>The joint does not move</source>
        <translation>Das Gelenk bewegt sich nicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="242"/>
        <source>Constraints</source>
        <translation>Einschränkungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="245"/>
        <source>Free rotation axes and the valid angle range per plane, in degrees</source>
        <translation>Freie Drehachsen und der gültige Winkelbereich je Ebene, in Grad</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="250"/>
        <source>The joint may rotate about its local {0} axis</source>
        <translation>Das Gelenk darf sich um seine lokale {0}-Achse drehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="258"/>
        <source>Lowest angle in the {0} plane</source>
        <translation>Kleinster Winkel in der {0}-Ebene</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="259"/>
        <source>Highest angle in the {0} plane</source>
        <translation>Größter Winkel in der {0}-Ebene</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="270"/>
        <source>Apply Constraints</source>
        <translation>Einschränkungen anwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="271"/>
        <source>Use these axes and ranges for the joint (one undo step)</source>
        <translation>Diese Achsen und Bereiche für das Gelenk verwenden (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="278"/>
        <source>Rotate Link</source>
        <translation>Gelenk drehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="279"/>
        <source>Turn the link by hand in a viewport (forward kinematics)</source>
        <translation>Das Gelenk in einer Ansicht von Hand drehen (Vorwärtskinematik)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="289"/>
        <source>Link stiffness 0 (stiff) .. 1 (moves freely) for kinematic animation</source>
        <translation>Gelenksteifigkeit 0 (steif) .. 1 (frei beweglich) für die kinematische Animation</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="295"/>
        <source>The joint&apos;s colour</source>
        <translation>Die Farbe des Gelenks</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="302"/>
        <source>Link Stiffness</source>
        <translation>Gelenksteifigkeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="311"/>
        <source>Why the last value was not used</source>
        <translation>Warum der letzte Wert nicht übernommen wurde</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="317"/>
        <source>Translation range</source>
        <translation>Verschiebebereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="320"/>
        <source>How far a translation link slides its child along the child&apos;s bone, from rest, in puppet units</source>
        <translation>Wie weit ein Schubgelenk sein Kind entlang dessen Knochen aus der Ruhelage verschiebt, in Puppeneinheiten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="325"/>
        <source>Min</source>
        <translation>Min</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="326"/>
        <source>How far the joint slides back from rest (negative: toward the child&apos;s tail)</source>
        <translation>Wie weit das Gelenk aus der Ruhelage zurückgleitet (negativ: zum Anfang des Kindes hin)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="328"/>
        <source>Max</source>
        <translation>Max</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="329"/>
        <source>How far the joint slides forward from rest</source>
        <translation>Wie weit das Gelenk aus der Ruhelage vorwärts gleitet</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="344"/>
        <source>Cone and twist limits</source>
        <translation>Kegel- und Verdrehgrenzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="347"/>
        <source>Instead of the bands per plane: the child&apos;s direction stays inside a cone, and its twist about that direction stays in a range</source>
        <translation>Statt der Bänder je Ebene: die Richtung des Kindes bleibt in einem Kegel, und seine Verdrehung um diese Richtung in einem Bereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="351"/>
        <source>Limit to a cone</source>
        <translation>Auf einen Kegel begrenzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="352"/>
        <source>Keep the child&apos;s direction inside a cone around an axis; a new cone points along the child&apos;s rest direction</source>
        <translation>Die Richtung des Kindes in einem Kegel um eine Achse halten; ein neuer Kegel zeigt in die Ruherichtung des Kindes</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="357"/>
        <source>Half angle</source>
        <translation>Halber Öffnungswinkel</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="360"/>
        <source>How far the child&apos;s direction may lean away from the cone&apos;s axis</source>
        <translation>Wie weit sich die Richtung des Kindes von der Kegelachse neigen darf</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="363"/>
        <source>Axis</source>
        <translation>Achse</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="372"/>
        <source>{0} of the cone&apos;s axis in the joint&apos;s frame (made unit length when used)</source>
        <translation>{0} der Kegelachse im Gelenkkoordinatensystem (bei Verwendung auf Länge 1 gebracht)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="378"/>
        <source>Aim at rest direction</source>
        <translation>Auf Ruherichtung ausrichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="379"/>
        <source>Point the cone&apos;s axis along the child&apos;s rest direction (one undo step)</source>
        <translation>Die Kegelachse in die Ruherichtung des Kindes legen (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="383"/>
        <source>Twist</source>
        <translation>Verdrehung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="386"/>
        <source>Lowest twist of the child about its own direction</source>
        <translation>Kleinste Verdrehung des Kindes um seine eigene Richtung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="387"/>
        <source>Highest twist of the child about its own direction</source>
        <translation>Größte Verdrehung des Kindes um seine eigene Richtung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="397"/>
        <source>Influence region</source>
        <translation>Einflussbereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="400"/>
        <source>The shape of the selected bone&apos;s influence region (Cut binds the points inside it): its exponents and how it is turned from the bone</source>
        <translation>Die Form des Einflussbereichs des gewählten Knochens (Schneiden bindet die Punkte darin): seine Exponenten und wie er gegen den Knochen gedreht ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="405"/>
        <source>The bone whose region these values shape</source>
        <translation>Der Knochen, dessen Bereich diese Werte formen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="409"/>
        <source>Exponent e</source>
        <translation>Exponent e</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="410"/>
        <source>Roundness across the bone: 1 is an ellipse, below 1 squarer, above 1 pinched (eq. 3.1)</source>
        <translation>Rundheit quer zum Knochen: 1 ist eine Ellipse, unter 1 eckiger, über 1 eingeschnürt (Gl. 3.1)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="412"/>
        <source>Exponent n</source>
        <translation>Exponent n</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="413"/>
        <source>Roundness along the bone: 1 is an ellipse, below 1 squarer, above 1 pinched (eq. 3.1)</source>
        <translation>Rundheit entlang des Knochens: 1 ist eine Ellipse, unter 1 eckiger, über 1 eingeschnürt (Gl. 3.1)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="431"/>
        <source>Turn the region about the bone&apos;s {0} axis (applied X, then Y, then Z)</source>
        <translation>Den Bereich um die {0}-Achse des Knochens drehen (angewandt X, dann Y, dann Z)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="441"/>
        <source>Motion stoppers (magnet)</source>
        <translation>Bewegungsstopper (Magnet)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="444"/>
        <source>Two motion stoppers of the element: the hand turns it between them, and near each a magnet pushes back so it slows before it stops</source>
        <translation>Zwei Bewegungsstopper des Elements: die Hand dreht es zwischen ihnen, und nahe jedem drückt ein Magnet zurück, sodass es vor dem Anschlag langsamer wird</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="449"/>
        <source>The element these stoppers belong to</source>
        <translation>Das Element, zu dem diese Stopper gehören</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="452"/>
        <source>Motion stoppers</source>
        <translation>Bewegungsstopper</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="453"/>
        <source>Give the element stoppers and magnets (a new one opens the way its finger opens a mouth: the thumb&apos;s part downward, the other fingers&apos; upward) or take them away — one undo step</source>
        <translation>Dem Element Stopper und Magnete geben (ein neues öffnet sich so, wie sein Finger ein Maul öffnet: das Teil des Daumens nach unten, das der anderen Finger nach oben) oder sie wegnehmen — ein Rückgängig-Schritt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="461"/>
        <source>Lower stopper</source>
        <translation>Unterer Stopper</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="462"/>
        <source>The stopper on the negative side of rest (about the hand&apos;s lateral axis)</source>
        <translation>Der Stopper auf der negativen Seite der Ruhelage (um die Querachse der Hand)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="464"/>
        <source>Upper stopper</source>
        <translation>Oberer Stopper</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="465"/>
        <source>The stopper on the positive side of rest</source>
        <translation>Der Stopper auf der positiven Seite der Ruhelage</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="466"/>
        <source>Strength</source>
        <translation>Stärke</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="467"/>
        <source>How hard the magnets push back near a stopper (0: a hard stop)</source>
        <translation>Wie stark die Magnete nahe einem Stopper zurückdrücken (0: ein harter Anschlag)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="468"/>
        <source>Reach</source>
        <translation>Reichweite</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="469"/>
        <source>How far before a stopper its magnet starts to push back</source>
        <translation>Wie weit vor einem Stopper sein Magnet zurückzudrücken beginnt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="487"/>
        <source>Use for the whole connection</source>
        <translation>Für die ganze Verbindung verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="488"/>
        <source>Give every element of this element&apos;s connection these stoppers (one undo step); the hand uses the magnet of the element nearest each fingertip</source>
        <translation>Jedem Element der Verbindung dieses Elements diese Stopper geben (ein Rückgängig-Schritt); die Hand nutzt den Magneten des Elements, das jeder Fingerspitze am nächsten ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="499"/>
        <source>Joint axes</source>
        <translation>Gelenkachsen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="502"/>
        <source>The frame the joint rotates in, turned from its parent&apos;s: its X, Y and Z are the rotation axes below. In a view, drag the tip of an axis to aim it</source>
        <translation>Das Koordinatensystem, in dem sich das Gelenk dreht, gegenüber dem des Elternelements gedreht: seine X-, Y- und Z-Achse sind die Drehachsen unten. In einer Ansicht die Spitze einer Achse ziehen, um sie auszurichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="752"/>
        <source>The translation&apos;s Min must not be above its Max</source>
        <translation>Das Min der Verschiebung darf nicht über ihrem Max liegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="791"/>
        <source>The cone&apos;s axis cannot be the zero vector</source>
        <translation>Die Kegelachse kann nicht der Nullvektor sein</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="814"/>
        <source>The lowest twist must not be above the highest</source>
        <translation>Die kleinste Verdrehung darf nicht über der größten liegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="879"/>
        <source>The lower stopper must not be above the upper one</source>
        <translation>Der untere Stopper darf nicht über dem oberen liegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="428"/>
        <location filename="../app/widgets/docks/link_options_dock.py" line="507"/>
        <source>Turn {0}</source>
        <translation>Drehung {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="515"/>
        <source>Turn the joint&apos;s frame about its parent&apos;s {0} axis (applied X, then Y, then Z)</source>
        <translation>Das Koordinatensystem des Gelenks um die {0}-Achse des Elternelements drehen (angewendet X, dann Y, dann Z)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="521"/>
        <source>Reset axes</source>
        <translation>Achsen zurücksetzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="522"/>
        <source>Use the parent&apos;s own axes again (one undo step)</source>
        <translation>Wieder die Achsen des Elternelements verwenden (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="529"/>
        <source>Where the joint&apos;s free axes point in the puppet, at rest</source>
        <translation>Wohin die freien Achsen des Gelenks in der Puppe in Ruhelage zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="568"/>
        <source>Bone {0} {1}</source>
        <translation>Knochen {0} {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="569"/>
        <source>Select a bone to shape its region</source>
        <translation>Einen Knochen wählen, um seinen Bereich zu formen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="583"/>
        <source>Select an element</source>
        <translation>Ein Element wählen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="585"/>
        <source>Element {0} {1}</source>
        <translation>Element {0} {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="601"/>
        <source>No link selected</source>
        <translation>Kein Gelenk gewählt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="604"/>
        <source>Link {0}: element {1} → {2}</source>
        <translation>Gelenk {0}: Element {1} → {2}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="635"/>
        <source>Free axes: {0}</source>
        <translation>Freie Achsen: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/link_options_dock.py" line="636"/>
        <source>No free rotation axis</source>
        <translation>Keine freie Drehachse</translation>
    </message>
</context>
<context>
    <name>MainWindow</name>
    <message>
        <location filename="../app/widgets/main_window.py" line="291"/>
        <source>&amp;Open…</source>
        <translation>Ö&amp;ffnen…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="292"/>
        <source>Open a puppet file, or a mesh to make a new puppet from it</source>
        <translation>Eine Puppendatei öffnen oder ein Mesh, aus dem eine neue Puppe wird</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="295"/>
        <source>&amp;Save</source>
        <translation>&amp;Speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="295"/>
        <source>Save the puppet with its rig</source>
        <translation>Die Puppe mit ihrem Rig speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="298"/>
        <source>Save &amp;As…</source>
        <translation>Speichern &amp;unter…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="298"/>
        <source>Save the puppet under a new name</source>
        <translation>Die Puppe unter neuem Namen speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="301"/>
        <source>&amp;Clear List</source>
        <translation>Liste &amp;leeren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="301"/>
        <source>Forget the recent files</source>
        <translation>Die zuletzt geöffneten Dateien vergessen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="304"/>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="304"/>
        <source>Close the studio</source>
        <translation>Das Studio schließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="319"/>
        <source>&amp;Frame All</source>
        <translation>&amp;Alles zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="320"/>
        <source>Move the camera so the whole puppet is in view</source>
        <translation>Die Kamera so bewegen, dass die ganze Puppe zu sehen ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="344"/>
        <source>&amp;About Puppet Studio</source>
        <translation>Ü&amp;ber Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="345"/>
        <source>Version and OpenGL information</source>
        <translation>Version und OpenGL-Informationen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="383"/>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="384"/>
        <source>Open, save and recent puppets</source>
        <translation>Öffnen, Speichern und zuletzt verwendete Puppen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="386"/>
        <source>Open &amp;Recent</source>
        <translation>&amp;Zuletzt geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="389"/>
        <source>Open one of the last puppets</source>
        <translation>Eine der letzten Puppen öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="404"/>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="514"/>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="559"/>
        <source>The file the puppet was opened from</source>
        <translation>Die Datei, aus der die Puppe geöffnet wurde</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="563"/>
        <source>Hull vertices, inner-layer points and bones of the puppet</source>
        <translation>Hüllenpunkte, Punkte der inneren Schicht und Knochen der Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="733"/>
        <source>This puppet has no hull (rig only): the 3D view stays empty.</source>
        <translation>Diese Puppe hat keine Hülle (nur ein Rig): die 3D-Ansicht bleibt leer.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="644"/>
        <location filename="../app/widgets/main_window.py" line="748"/>
        <source>Untitled</source>
        <translation>Unbenannt</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="164"/>
        <source>Autosave failed: {0}</source>
        <translation>Automatisches Speichern fehlgeschlagen: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="226"/>
        <source>Workspace</source>
        <translation>Arbeitsbereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="231"/>
        <source>Show or hide the workspace switcher</source>
        <translation>Den Umschalter der Arbeitsbereiche zeigen oder verbergen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="308"/>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="311"/>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederherstellen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="314"/>
        <source>Take back the last edit</source>
        <translation>Die letzte Bearbeitung zurücknehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="315"/>
        <source>Do the edit you took back again</source>
        <translation>Die zurückgenommene Bearbeitung erneut ausführen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="323"/>
        <source>&amp;Reset Layout</source>
        <translation>Anordnung &amp;zurücksetzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="324"/>
        <source>Put every dock back where it was at the first start</source>
        <translation>Jedes Fenster dorthin zurücksetzen, wo es beim ersten Start war</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="327"/>
        <source>&amp;Perform with Glove</source>
        <translation>Mit Handschuh &amp;spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="328"/>
        <source>Drive the puppet live from the chosen glove</source>
        <translation>Die Puppe live mit dem gewählten Handschuh spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="331"/>
        <source>&amp;Export…</source>
        <translation>&amp;Exportieren…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="332"/>
        <source>Write the take the timeline plays as GLB, BVH, MP4 or a PNG sequence</source>
        <translation>Die Aufnahme, die die Zeitleiste abspielt, als GLB, BVH, MP4 oder PNG-Sequenz schreiben</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="335"/>
        <source>&amp;Record Take</source>
        <translation>Aufnahme &amp;starten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="336"/>
        <source>Record a take from the glove (with the timeline&apos;s countdown and armed channels); again to stop</source>
        <translation>Eine Aufnahme vom Handschuh machen (mit Countdown und scharfgeschalteten Kanälen der Zeitleiste); erneut zum Beenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="340"/>
        <source>&amp;Play / Pause Take</source>
        <translation>Aufnahme &amp;abspielen / anhalten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="341"/>
        <source>Play or pause the take in the timeline</source>
        <translation>Die Aufnahme in der Zeitleiste abspielen oder anhalten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="348"/>
        <source>&amp;Mouth Puppet Assistant…</source>
        <translation>&amp;Mundpuppen-Assistent…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="349"/>
        <source>Rig a talking mouth puppet in one step: click the two mouth corners in the front view, look at the proposal, accept</source>
        <translation>Eine sprechende Mundpuppe in einem Schritt riggen: die beiden Mundwinkel in der Vorderansicht anklicken, den Vorschlag ansehen, annehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="355"/>
        <source>&amp;Edit Rig</source>
        <translation>Rig &amp;bearbeiten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="356"/>
        <source>Drags edit bones, handles and ranges</source>
        <translation>Ziehen bearbeitet Knochen, Griffe und Bereiche</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="357"/>
        <source>&amp;Animation Mode</source>
        <translation>&amp;Animationsmodus</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="358"/>
        <source>Moves go to the puppet: drag a part to pose it</source>
        <translation>Bewegungen gehen an die Puppe: ein Teil ziehen, um es zu posieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="359"/>
        <source>&amp;Kinematic Animation</source>
        <translation>&amp;Kinematische Animation</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="360"/>
        <source>Drag an end effector and the whole chain follows (CCD)</source>
        <translation>Einen Endeffektor ziehen, die ganze Kette folgt (CCD)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="372"/>
        <source>&amp;Hull</source>
        <translation>&amp;Hülle</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="372"/>
        <source>&amp;Wireframe</source>
        <translation>&amp;Drahtgitter</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="373"/>
        <source>&amp;Inner Layer Points</source>
        <translation>&amp;Innere Schichtpunkte</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="374"/>
        <source>&amp;Bound Points</source>
        <translation>&amp;Gebundene Punkte</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="374"/>
        <source>B&amp;ones</source>
        <translation>&amp;Knochen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="375"/>
        <source>In&amp;fluence Regions</source>
        <translation>&amp;Einflussbereiche</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="375"/>
        <source>Bo&amp;xes</source>
        <translation>&amp;Quader</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="376"/>
        <source>Link &amp;Ranges</source>
        <translation>Gelenk&amp;bereiche</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="376"/>
        <source>&amp;Magnets</source>
        <translation>&amp;Magnete</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="377"/>
        <source>Hand &amp;Model</source>
        <translation>Hand&amp;modell</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="378"/>
        <source>Rig in the Main &amp;View</source>
        <translation>Rig in der &amp;Hauptansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="400"/>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="400"/>
        <source>Undo and redo</source>
        <translation>Rückgängig und Wiederherstellen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="405"/>
        <source>Camera, viewports and docks</source>
        <translation>Kamera, Ansichten und Fenster</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="408"/>
        <source>&amp;Workspace</source>
        <translation>&amp;Arbeitsbereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="411"/>
        <source>Rig to build the puppet, Perform to play it</source>
        <translation>Rig, um die Puppe zu bauen, Spielen, um sie zu spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="417"/>
        <source>Show or hide the {0}</source>
        <translation>{0} ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="429"/>
        <source>&amp;Input</source>
        <translation>&amp;Eingabe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="430"/>
        <source>The data glove and what it drives</source>
        <translation>Der Datenhandschuh und was er bewegt</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="439"/>
        <source>&amp;Options</source>
        <translation>&amp;Optionen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="440"/>
        <source>What is drawn, the skin, the language</source>
        <translation>Was gezeichnet wird, die Haut, die Sprache</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="441"/>
        <source>Puppet &amp;Visualization</source>
        <translation>Puppen&amp;darstellung</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="443"/>
        <source>Choose the layers the views draw</source>
        <translation>Die Schichten wählen, die die Ansichten zeichnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="449"/>
        <source>Show or hide this layer in the views</source>
        <translation>Diese Schicht in den Ansichten ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="458"/>
        <source>&amp;Inner Layer…</source>
        <translation>&amp;Innere Schicht…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="459"/>
        <source>The inner layer&apos;s density and inset, and a rebuild with them</source>
        <translation>Dichte und Einzug der inneren Schicht und ein Neuaufbau damit</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="463"/>
        <source>Stream over &amp;VMC/OSC</source>
        <translation>Über &amp;VMC/OSC senden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="464"/>
        <source>While performing, send every frame to {0}:{1} over VMC/OSC (UDP) so other tools can receive the performance</source>
        <translation>Beim Spielen jedes Bild über VMC/OSC (UDP) an {0}:{1} senden, damit andere Programme die Darbietung empfangen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="473"/>
        <source>VMC &amp;Bone Map…</source>
        <translation>VMC-&amp;Knochenzuordnung…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="474"/>
        <source>Which puppet part drives which humanoid bone of a VMC receiver (sent as /VMC/Ext/Bone/Pos while streaming)</source>
        <translation>Welches Puppenteil welchen humanoiden Knochen eines VMC-Empfängers bewegt (beim Senden als /VMC/Ext/Bone/Pos übertragen)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="479"/>
        <source>Whole-puppet &amp;motion</source>
        <translation>&amp;Bewegung der ganzen Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="480"/>
        <source>While performing, the glove&apos;s position and orientation move and turn the whole puppet</source>
        <translation>Beim Spielen bewegen und drehen Position und Ausrichtung des Handschuhs die ganze Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="485"/>
        <source>&amp;Language</source>
        <translation>&amp;Sprache</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="491"/>
        <source>System Language</source>
        <translation>Systemsprache</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="500"/>
        <source>&amp;Action</source>
        <translation>&amp;Aktion</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="501"/>
        <source>What a drag in the viewports does</source>
        <translation>Was ein Ziehen in den Ansichten bewirkt</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="555"/>
        <source>Time from a glove sample to the skin drawn: median and 99th percentile</source>
        <translation>Zeit vom Handschuh-Messwert bis zur gezeichneten Haut: Median und 99. Perzentil</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="646"/>
        <source>Recover unsaved work?</source>
        <translation>Ungesicherte Arbeit wiederherstellen?</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="647"/>
        <source>The studio did not close properly last time. Unsaved changes to {0} were kept at {1}. Recover them?</source>
        <translation>Das Studio wurde beim letzten Mal nicht ordnungsgemäß beendet. Ungesicherte Änderungen an {0} wurden um {1} aufbewahrt. Wiederherstellen?</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="657"/>
        <source>Cannot recover</source>
        <translation>Wiederherstellung nicht möglich</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="663"/>
        <source>Recovered {0}: save it to keep it.</source>
        <translation>{0} wiederhergestellt: speichern, um es zu behalten.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="701"/>
        <source>Open a mesh first: the assistant rigs the puppet&apos;s mouth</source>
        <translation>Öffnen Sie zuerst ein Netz: der Assistent riggt den Mund der Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="751"/>
        <source>{0}[*] — Puppet Studio</source>
        <translation>{0}[*] — Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="754"/>
        <source>No file</source>
        <translation>Keine Datei</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="756"/>
        <source>{0} (new puppet, not saved yet)</source>
        <translation>{0} (neue Puppe, noch nicht gespeichert)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="765"/>
        <source>{0} vertices · {1} inner points · {2} bones</source>
        <translation>{0} Punkte · {1} innere Punkte · {2} Knochen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="795"/>
        <source>Cannot use the glove</source>
        <translation>Der Handschuh kann nicht verwendet werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="800"/>
        <source>Reading the glove only: {0}</source>
        <translation>Nur der Handschuh wird gelesen: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="816"/>
        <source>Latency: measuring…</source>
        <translation>Latenz: wird gemessen…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="865"/>
        <source>Cannot stream to {0}:{1}: {2}</source>
        <translation>Senden an {0}:{1} nicht möglich: {2}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="834"/>
        <source>the puppet has no hull to move</source>
        <translation>die Puppe hat keine Hülle, die sich bewegen könnte</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="487"/>
        <source>The language of the studio (switches at once)</source>
        <translation>Die Sprache des Studios (wechselt sofort)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="494"/>
        <source>Switch the studio to this language now</source>
        <translation>Das Studio jetzt auf diese Sprache umstellen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="515"/>
        <source>First steps, keyboard shortcuts, the start page</source>
        <translation>Erste Schritte, Tastenkürzel, die Startseite</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="517"/>
        <source>&amp;Quick Start</source>
        <translation>&amp;Schnellstart</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="518"/>
        <source>The first steps: open, rig, calibrate, perform, record, export</source>
        <translation>Die ersten Schritte: öffnen, riggen, kalibrieren, spielen, aufnehmen, exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="521"/>
        <source>&amp;Keyboard Shortcuts</source>
        <translation>&amp;Tastenkürzel</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="522"/>
        <source>Every key of the studio</source>
        <translation>Alle Tasten des Studios</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="524"/>
        <source>&amp;Start Page…</source>
        <translation>S&amp;tartseite…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="525"/>
        <source>The bundled puppets, opening a mesh, the mouth assistant, calibration</source>
        <translation>Die mitgelieferten Puppen, ein Netz öffnen, der Maul-Assistent, Kalibrierung</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="528"/>
        <source>&amp;Guided Calibration…</source>
        <translation>&amp;Geführte Kalibrierung…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="529"/>
        <source>Calibrate the glove step by step: open hand, fist, rest</source>
        <translation>Den Handschuh Schritt für Schritt kalibrieren: offene Hand, Faust, Ruhe</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="587"/>
        <source>The studio speaks {0} now.</source>
        <translation>Das Studio spricht jetzt {0}.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="916"/>
        <source>The skin simulation blew up and was put back to its last good state ({0} times): lower the spring constant or the timestep in Skin Simulation</source>
        <translation>Die Hautsimulation ist explodiert und wurde auf ihren letzten guten Zustand zurückgesetzt ({0}-mal): Federkonstante oder Zeitschritt in der Hautsimulation verringern</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="935"/>
        <source>Capture glove calibration</source>
        <translation>Handschuh-Kalibrierung erfassen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="940"/>
        <source>The glove was lost; waiting for it…</source>
        <translation>Der Handschuh ist verloren gegangen; warte auf ihn…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="941"/>
        <source>Glove lost</source>
        <translation>Handschuh verloren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="942"/>
        <source>The glove stopped sending. The puppet holds its pose, then returns to rest; plug the glove back in to go on.</source>
        <translation>Der Handschuh sendet nicht mehr. Die Puppe hält ihre Pose und kehrt dann in die Ruhelage zurück; den Handschuh wieder anschließen, um weiterzumachen.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="951"/>
        <source>The glove is back.</source>
        <translation>Der Handschuh ist wieder da.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="956"/>
        <source>Performance stopped</source>
        <translation>Vorstellung angehalten</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="957"/>
        <source>The performance stopped because of an error:

{0}</source>
        <translation>Die Vorstellung wurde wegen eines Fehlers angehalten:

{0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="967"/>
        <source>Latency p50 {0:.1f} ms · p99 {1:.1f} ms</source>
        <translation>Latenz p50 {0:.1f} ms · p99 {1:.1f} ms</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="981"/>
        <source>Expression: the live glove</source>
        <translation>Ausdruck: der Live-Handschuh</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="985"/>
        <source>Expression: {0}</source>
        <translation>Ausdruck: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="990"/>
        <source>The new connection matrix is used from the next performance.</source>
        <translation>Die neue Verbindungsmatrix gilt ab der nächsten Vorstellung.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1007"/>
        <source>Cannot record</source>
        <translation>Aufnahme nicht möglich</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1008"/>
        <source>This puppet cannot be performed, so there is nothing to record (it needs a hull and a rig).</source>
        <translation>Diese Puppe kann nicht gespielt werden, also gibt es nichts aufzunehmen (sie braucht eine Hülle und ein Rig).</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1023"/>
        <source>Nothing to export</source>
        <translation>Nichts zu exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1024"/>
        <source>Record a take or select one in the timeline first.</source>
        <translation>Zuerst eine Aufnahme machen oder eine in der Zeitleiste auswählen.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1048"/>
        <source>Exported {0}</source>
        <translation>{0} exportiert</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1063"/>
        <source>Opening {0} was cancelled; nothing changed</source>
        <translation>Öffnen von {0} abgebrochen; nichts wurde geändert</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1067"/>
        <source>Cannot open puppet</source>
        <translation>Puppe kann nicht geöffnet werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1073"/>
        <source>Opened {0}</source>
        <translation>{0} geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1079"/>
        <source>Opened {0}, with {1} value(s) changed: {2}</source>
        <translation>{0} geöffnet, {1} Wert(e) geändert: {2}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1086"/>
        <source>Opening {0}</source>
        <translation>{0} wird geöffnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1087"/>
        <source>Opening {0}…</source>
        <translation>{0} wird geöffnet…</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1088"/>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1111"/>
        <source>The file {0} could not be used.</source>
        <translation>Die Datei {0} konnte nicht verwendet werden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1114"/>
        <source>Line {0}: {1}</source>
        <translation>Zeile {0}: {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1122"/>
        <source>Puppets and meshes ({0})</source>
        <translation>Puppen und Meshes ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1123"/>
        <location filename="../app/widgets/main_window.py" line="1147"/>
        <source>Puppets (*.xml)</source>
        <translation>Puppen (*.xml)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1124"/>
        <source>Meshes ({0})</source>
        <translation>Meshes ({0})</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1125"/>
        <source>All files (*)</source>
        <translation>Alle Dateien (*)</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1128"/>
        <source>Open Puppet</source>
        <translation>Puppe öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1147"/>
        <source>Save Puppet As</source>
        <translation>Puppe speichern unter</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1165"/>
        <location filename="../app/widgets/main_window.py" line="1169"/>
        <source>Cannot save puppet</source>
        <translation>Puppe kann nicht gespeichert werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1180"/>
        <source>Saved {0}</source>
        <translation>{0} gespeichert</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1188"/>
        <source>Unsaved changes</source>
        <translation>Ungespeicherte Änderungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1189"/>
        <source>{0} has unsaved changes. Save them first?</source>
        <translation>{0} hat ungespeicherte Änderungen. Zuerst speichern?</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1211"/>
        <source>Removed from the recent files because they no longer exist: {0}</source>
        <translation>Aus den zuletzt geöffneten Dateien entfernt, weil sie nicht mehr existieren: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1224"/>
        <source>Open {0}</source>
        <translation>{0} öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1229"/>
        <source>No recent files</source>
        <translation>Keine zuletzt geöffneten Dateien</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1232"/>
        <location filename="../app/widgets/main_window.py" line="1233"/>
        <source>Files you open or save appear here</source>
        <translation>Dateien, die Sie öffnen oder speichern, erscheinen hier</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1336"/>
        <source>OpenGL 3.3 core view</source>
        <translation>OpenGL-3.3-Core-Ansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1338"/>
        <source>About Puppet Studio</source>
        <translation>Über Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/main_window.py" line="1339"/>
        <source>&lt;b&gt;Puppet Studio&lt;/b&gt; {0}&lt;br&gt;&lt;br&gt;Rig any 3D puppet model and perform it live with the mouse or a data glove, with a physical skin.&lt;br&gt;&lt;br&gt;After D. Bierwirth, Bauhaus-Universität Weimar, 2008.&lt;br&gt;&lt;br&gt;Qt {1} · {2}</source>
        <translation>&lt;b&gt;Puppet Studio&lt;/b&gt; {0}&lt;br&gt;&lt;br&gt;Jedes 3D-Puppenmodell riggen und live mit der Maus oder einem Datenhandschuh spielen, mit physikalischer Haut.&lt;br&gt;&lt;br&gt;Nach D. Bierwirth, Bauhaus-Universität Weimar, 2008.&lt;br&gt;&lt;br&gt;Qt {1} · {2}</translation>
    </message>
</context>
<context>
    <name>MouthAssistantDialog</name>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="44"/>
        <source>Mouth Puppet Assistant</source>
        <translation>Mundpuppen-Assistent</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="58"/>
        <source>What to click next in the front view</source>
        <translation>Was als Nächstes in der Vorderansicht anzuklicken ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="60"/>
        <source>I will also click the hinge</source>
        <translation>Ich klicke auch das Gelenk an</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="63"/>
        <source>After the corners, click where the jaws should hinge (the wrist of the hand inside); without it the hinge goes behind and a little below the mouth</source>
        <translation>Nach den Mundwinkeln dorthin klicken, wo sich die Kiefer drehen sollen (das Handgelenk der Hand darin); ohne diesen Klick liegt das Gelenk hinter und etwas unter dem Mund</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="70"/>
        <source>The proposed rig, shown in the views</source>
        <translation>Das vorgeschlagene Rig, in den Ansichten gezeigt</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="73"/>
        <source>Accept</source>
        <translation>Annehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="77"/>
        <source>Add the proposed jaws, magnets, fingertips and finger connections as one undo step</source>
        <translation>Die vorgeschlagenen Kiefer, Magnete, Fingerspitzen und Fingerverbindungen als einen Rückgängig-Schritt hinzufügen</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="79"/>
        <source>Start Over</source>
        <translation>Neu beginnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="81"/>
        <source>Forget the clicks and the proposal</source>
        <translation>Die Klicks und den Vorschlag verwerfen</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="84"/>
        <source>Close the assistant and leave the puppet as it was</source>
        <translation>Den Assistenten schließen und die Puppe lassen, wie sie war</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="106"/>
        <source>Step 1: click the left corner of the mouth in the front view.</source>
        <translation>Schritt 1: den linken Mundwinkel in der Vorderansicht anklicken.</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="107"/>
        <source>Step 2: click the right corner of the mouth in the front view.</source>
        <translation>Schritt 2: den rechten Mundwinkel in der Vorderansicht anklicken.</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="108"/>
        <source>Step 3: click the hinge (where the jaws turn) in the front view.</source>
        <translation>Schritt 3: das Gelenk (wo sich die Kiefer drehen) in der Vorderansicht anklicken.</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="113"/>
        <source>The proposal is shown in the views. Accept adds it as one undo step.</source>
        <translation>Der Vorschlag wird in den Ansichten gezeigt. Annehmen fügt ihn als einen Rückgängig-Schritt hinzu.</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="147"/>
        <source>left corner</source>
        <translation>linker Mundwinkel</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="147"/>
        <source>right corner</source>
        <translation>rechter Mundwinkel</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="147"/>
        <source>hinge</source>
        <translation>Gelenk</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="149"/>
        <source>{0} at ({1:.3g}, {2:.3g}, {3:.3g})</source>
        <translation>{0} bei ({1:.3g}, {2:.3g}, {3:.3g})</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="151"/>
        <source>{0} of {1} points picked: {2}.</source>
        <translation>{0} von {1} Punkten gewählt: {2}.</translation>
    </message>
    <message>
        <location filename="../app/widgets/mouth_assistant_dialog.py" line="211"/>
        <source>That click missed the puppet: click on the mouth</source>
        <translation>Dieser Klick hat die Puppe verfehlt: auf den Mund klicken</translation>
    </message>
</context>
<context>
    <name>PuppetViewport</name>
    <message>
        <location filename="../app/widgets/viewport.py" line="141"/>
        <source>Drag to orbit, Shift+drag or middle-drag to pan, wheel or right-drag to zoom, F to frame all</source>
        <translation>Ziehen zum Drehen, Umschalt+Ziehen oder Mitteltaste zum Verschieben, Mausrad oder Rechtsziehen zum Zoomen, F zeigt alles</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="145"/>
        <source>3D view: drag to orbit, Shift+drag to pan, wheel to zoom, F frames all</source>
        <translation>3D-Ansicht: Ziehen dreht, Umschalt+Ziehen verschiebt, Mausrad zoomt, F zeigt alles</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="256"/>
        <source>No OpenGL context could be created for the 3D view.</source>
        <translation>Für die 3D-Ansicht konnte kein OpenGL-Kontext erzeugt werden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="265"/>
        <source>The 3D view needs OpenGL 3.3; this system offers {0}.{1}.</source>
        <translation>Die 3D-Ansicht braucht OpenGL 3.3; dieses System bietet {0}.{1}.</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="275"/>
        <source>The 3D view cannot start: {0}</source>
        <translation>Die 3D-Ansicht kann nicht starten: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="331"/>
        <source>The 3D view stopped drawing: {0}</source>
        <translation>Die 3D-Ansicht zeichnet nicht mehr: {0}</translation>
    </message>
</context>
<context>
    <name>QDockWidget</name>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="579"/>
        <source>Front View</source>
        <translation>Vorderansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="579"/>
        <source>Side View</source>
        <translation>Seitenansicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="580"/>
        <source>Top View</source>
        <translation>Draufsicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="581"/>
        <source>Show or hide the front editing view (looking along -Z)</source>
        <translation>Die vordere Bearbeitungsansicht ein- oder ausblenden (Blick entlang -Z)</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="582"/>
        <source>Show or hide the side editing view (looking along -X)</source>
        <translation>Die seitliche Bearbeitungsansicht ein- oder ausblenden (Blick entlang -X)</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="583"/>
        <source>Show or hide the top editing view (looking down)</source>
        <translation>Die Bearbeitungsansicht von oben ein- oder ausblenden (Blick nach unten)</translation>
    </message>
</context>
<context>
    <name>QuickStartDialog</name>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="27"/>
        <source>Quick Start</source>
        <translation>Schnellstart</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="32"/>
        <source>The studio&apos;s first steps</source>
        <translation>Die ersten Schritte im Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="42"/>
        <source>Choose a puppet</source>
        <translation>Eine Puppe wählen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="43"/>
        <source>The start page shows the bundled puppets (the frog, the teddy and the thesis&apos;s demos): click one. &lt;b&gt;File → Open…&lt;/b&gt; (Ctrl+O) opens a puppet (.xml) or any mesh (.obj, .ply, .stl, .off, .gltf, .glb); a mesh becomes a new puppet with its inner layer. You can also drop a file onto the window.</source>
        <translation>Die Startseite zeigt die mitgelieferten Puppen (den Frosch, den Teddy und die Beispiele der Diplomarbeit): klicken Sie eine an. &lt;b&gt;Datei → Öffnen…&lt;/b&gt; (Strg+O) öffnet eine Puppe (.xml) oder ein beliebiges Netz (.obj, .ply, .stl, .off, .gltf, .glb); aus einem Netz wird eine neue Puppe mit ihrer inneren Schicht. Sie können eine Datei auch auf das Fenster ziehen.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="48"/>
        <source>Rig it (workspace Rig, Ctrl+1)</source>
        <translation>Riggen (Arbeitsbereich Rig, Strg+1)</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="49"/>
        <source>In &lt;b&gt;Skeleton&lt;/b&gt; press &lt;b&gt;New&lt;/b&gt; and drag in an editing view from where a bone starts to where it ends. Shift + click a node of one bone, then of another, to link them into a chain. Select a bone, press &lt;b&gt;Show Cut&lt;/b&gt; to see its influence region, then &lt;b&gt;Cut&lt;/b&gt; to bind the points inside it. &lt;b&gt;Link Options&lt;/b&gt; sets the joint type, axes, ranges and stiffness. For a talking mouth, &lt;b&gt;Action → Mouth Puppet Assistant…&lt;/b&gt; does all of this in one step.</source>
        <translation>Drücken Sie in &lt;b&gt;Skelett&lt;/b&gt; auf &lt;b&gt;Neu&lt;/b&gt; und ziehen Sie in einer Bearbeitungsansicht vom Anfang eines Knochens zu seinem Ende. Umschalt + Klick auf einen Knoten eines Knochens, dann eines anderen, verbindet sie zu einer Kette. Wählen Sie einen Knochen, drücken Sie &lt;b&gt;Schnitt zeigen&lt;/b&gt;, um seinen Einflussbereich zu sehen, dann &lt;b&gt;Schneiden&lt;/b&gt;, um die Punkte darin zu binden. &lt;b&gt;Gelenkoptionen&lt;/b&gt; legt Gelenktyp, Achsen, Bereiche und Steifigkeit fest. Für ein sprechendes Maul erledigt &lt;b&gt;Aktion → Maulpuppen-Assistent…&lt;/b&gt; all das in einem Schritt.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="56"/>
        <source>Try it with the mouse</source>
        <translation>Mit der Maus ausprobieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="57"/>
        <source>&lt;b&gt;Action → Animation Mode&lt;/b&gt; (Ctrl+M): drag a part to pose it. &lt;b&gt;Kinematic Animation&lt;/b&gt; (Ctrl+K): drag an end effector and the chain follows. Every gesture is one step of &lt;b&gt;Edit → Undo&lt;/b&gt; (Ctrl+Z).</source>
        <translation>&lt;b&gt;Aktion → Animationsmodus&lt;/b&gt; (Strg+M): ziehen Sie ein Teil, um es zu stellen. &lt;b&gt;Kinematische Animation&lt;/b&gt; (Strg+K): ziehen Sie einen Endeffektor, und die Kette folgt. Jede Geste ist ein Schritt von &lt;b&gt;Bearbeiten → Rückgängig&lt;/b&gt; (Strg+Z).</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="60"/>
        <source>Calibrate the glove (workspace Perform, Ctrl+2)</source>
        <translation>Den Handschuh kalibrieren (Arbeitsbereich Spielen, Strg+2)</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="61"/>
        <source>In &lt;b&gt;Data Glove&lt;/b&gt; choose your glove (the simulated one always works), press &lt;b&gt;Connect&lt;/b&gt;, then &lt;b&gt;Guided Calibration…&lt;/b&gt;: open the hand wide, make a fist, then rest the hand inside the puppet, each with a countdown. The studio checks that the hand really moved and asks again when it did not.</source>
        <translation>Wählen Sie in &lt;b&gt;Datenhandschuh&lt;/b&gt; Ihren Handschuh (der simulierte geht immer), drücken Sie &lt;b&gt;Verbinden&lt;/b&gt;, dann &lt;b&gt;Geführte Kalibrierung…&lt;/b&gt;: Hand weit öffnen, Faust machen, dann die Hand in der Puppe ruhen lassen, jeweils mit Countdown. Das Studio prüft, ob sich die Hand wirklich bewegt hat, und fragt sonst noch einmal.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="66"/>
        <source>Perform</source>
        <translation>Spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="67"/>
        <source>&lt;b&gt;Input → Perform with Glove&lt;/b&gt; (F5): opening your hand opens the puppet&apos;s mouth. &lt;b&gt;Connection Matrix&lt;/b&gt; says which finger drives what; the &lt;b&gt;Expressions&lt;/b&gt; call up Normal, Happy, Sad and Funny, and &lt;b&gt;Live Glove&lt;/b&gt; hands the mouth back to the glove.</source>
        <translation>&lt;b&gt;Eingabe → Mit Handschuh spielen&lt;/b&gt; (F5): öffnen Sie die Hand, öffnet sich das Maul der Puppe. Die &lt;b&gt;Verbindungsmatrix&lt;/b&gt; sagt, welcher Finger was bewegt; die &lt;b&gt;Ausdrücke&lt;/b&gt; rufen Normal, Fröhlich, Traurig und Lustig ab, und &lt;b&gt;Live-Handschuh&lt;/b&gt; gibt das Maul an den Handschuh zurück.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="71"/>
        <source>Record and export</source>
        <translation>Aufnehmen und exportieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="72"/>
        <source>In the &lt;b&gt;Timeline&lt;/b&gt; press &lt;b&gt;Record&lt;/b&gt; (Ctrl+R): a countdown, then the take runs until you press it again. Play it back (Ctrl+Space), layer takes, and write them with &lt;b&gt;File → Export…&lt;/b&gt; as GLB, BVH, MP4 or PNG pictures.</source>
        <translation>Drücken Sie in der &lt;b&gt;Zeitleiste&lt;/b&gt; auf &lt;b&gt;Aufnehmen&lt;/b&gt; (Strg+R): ein Countdown, dann läuft die Aufnahme, bis Sie erneut drücken. Spielen Sie sie ab (Strg+Leertaste), legen Sie Aufnahmen übereinander und schreiben Sie sie mit &lt;b&gt;Datei → Exportieren…&lt;/b&gt; als GLB, BVH, MP4 oder PNG-Bilder.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="76"/>
        <source>Save</source>
        <translation>Speichern</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="77"/>
        <source>&lt;b&gt;File → Save&lt;/b&gt; (Ctrl+S) writes the rig, the bindings, the hand model and the glove calibration into the puppet&apos;s XML. The studio autosaves and offers the work back after a crash.</source>
        <translation>&lt;b&gt;Datei → Speichern&lt;/b&gt; (Strg+S) schreibt Rig, Bindungen, Handmodell und Handschuh-Kalibrierung in die XML-Datei der Puppe. Das Studio sichert automatisch und bietet die Arbeit nach einem Absturz wieder an.</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="82"/>
        <source>Every control explains itself in its tooltip and in the status bar. &lt;b&gt;Help → Keyboard Shortcuts&lt;/b&gt; lists every key.</source>
        <translation>Jedes Bedienelement erklärt sich in seinem Tooltip und in der Statusleiste. &lt;b&gt;Hilfe → Tastenkürzel&lt;/b&gt; listet alle Tasten.</translation>
    </message>
</context>
<context>
    <name>SceneViewport</name>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="233"/>
        <source>The final puppet: drag empty space to orbit, Shift+drag or middle-drag to pan, wheel to zoom; click to select; F frames all, Shift+F the selection</source>
        <translation>Die fertige Puppe: freie Fläche ziehen zum Kreisen, Umschalt+Ziehen oder mittlere Taste zum Verschieben, Mausrad zum Zoomen; Klick wählt aus; F zeigt alles, Umschalt+F die Auswahl</translation>
    </message>
    <message>
        <location filename="../app/widgets/scene/editor_viewport.py" line="239"/>
        <source>Editing view: drag gizmos, nodes and boxes to edit (Alt+drag a node to take it out of its joint), empty space to pan, wheel to zoom; Shift+click two nodes or boxes to link them; D: new nodes halfway into the mesh or on its inner layer; F frames all, Shift+F the selection, Delete removes the selection, Esc cancels</source>
        <translation>Bearbeitungsansicht: Griffe, Knoten und Quader ziehen zum Bearbeiten (Alt+Ziehen löst einen Knoten aus seinem Gelenk), freie Fläche zum Verschieben, Mausrad zum Zoomen; Umschalt+Klick auf zwei Knoten oder Quader verbindet sie; D: neue Knoten halb ins Netz oder auf seine innere Schicht; F passt alles ein, Umschalt+F die Auswahl, Entf entfernt die Auswahl, Esc bricht ab</translation>
    </message>
</context>
<context>
    <name>ShortcutsDialog</name>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="111"/>
        <source>Keyboard Shortcuts</source>
        <translation>Tastenkürzel</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="114"/>
        <source>Orbit the main view</source>
        <translation>Die Hauptansicht umkreisen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="114"/>
        <source>Drag</source>
        <translation>Ziehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="115"/>
        <source>Pan the view</source>
        <translation>Die Ansicht verschieben</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="115"/>
        <source>Middle-drag or Shift + drag</source>
        <translation>Mittlere Taste ziehen oder Umschalt + Ziehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="116"/>
        <source>Zoom the view</source>
        <translation>Die Ansicht zoomen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="116"/>
        <source>Wheel or right-drag</source>
        <translation>Mausrad oder rechte Taste ziehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="117"/>
        <source>Frame the selection</source>
        <translation>Die Auswahl einpassen</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="122"/>
        <source>What each key does</source>
        <translation>Was jede Taste tut</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="123"/>
        <source>Command</source>
        <translation>Befehl</translation>
    </message>
    <message>
        <location filename="../app/widgets/help_dialogs.py" line="123"/>
        <source>Keys</source>
        <translation>Tasten</translation>
    </message>
</context>
<context>
    <name>SkeletonDock</name>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="48"/>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="62"/>
        <source>Skeleton</source>
        <translation>Skelett</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="49"/>
        <source>Show or hide the skeleton and its connection list</source>
        <translation>Das Skelett und seine Verbindungsliste ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="59"/>
        <source>Structure</source>
        <translation>Struktur</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="60"/>
        <source>Mark the movable parts with bones or with boxes</source>
        <translation>Die beweglichen Teile mit Knochen oder mit Quadern markieren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="63"/>
        <source>Rig the puppet with bones and links</source>
        <translation>Die Puppe mit Knochen und Gelenken riggen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="64"/>
        <source>Boxes</source>
        <translation>Quader</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="65"/>
        <source>Rig the puppet with boxes around its parts</source>
        <translation>Die Puppe mit Quadern um ihre Teile riggen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="77"/>
        <source>Connection List</source>
        <translation>Verbindungsliste</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="78"/>
        <source>The chains of the rig; the active one is drawn blue</source>
        <translation>Die Ketten des Rigs; die aktive wird blau gezeichnet</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="82"/>
        <source>Select a connection to make it the active chain (drawn blue)</source>
        <translation>Eine Verbindung wählen, um sie zur aktiven Kette zu machen (blau gezeichnet)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="90"/>
        <source>New</source>
        <translation>Neu</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="91"/>
        <source>Draw a new bone (or box) in an editing viewport</source>
        <translation>Einen neuen Knochen (oder Quader) in einer Bearbeitungsansicht zeichnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="95"/>
        <source>Show Cut</source>
        <translation>Schnitt zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="96"/>
        <source>Show the influence region of the selected bone and the points inside it</source>
        <translation>Den Einflussbereich des gewählten Knochens und die Punkte darin zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="101"/>
        <source>Cut</source>
        <translation>Schneiden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="102"/>
        <source>Bind the inner points inside the influence regions to their bones</source>
        <translation>Die inneren Punkte in den Einflussbereichen an ihre Knochen binden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="106"/>
        <source>Link Range</source>
        <translation>Gelenkbereich</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="107"/>
        <source>Show the joints&apos; valid ranges as fans you can drag open or closed</source>
        <translation>Die gültigen Bereiche der Gelenke als Fächer zeigen, die sich auf- und zuziehen lassen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="126"/>
        <source>Connection {0}</source>
        <translation>Verbindung {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="127"/>
        <source>{0} — {1} links</source>
        <translation>{0} — {1} Gelenke</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="130"/>
        <source>Make “{0}” the active chain</source>
        <translation>„{0}“ zur aktiven Kette machen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="160"/>
        <source>Draw a new bone in an editing viewport</source>
        <translation>Einen neuen Knochen in einer Bearbeitungsansicht zeichnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="162"/>
        <source>Draw a new box in an editing viewport</source>
        <translation>Einen neuen Quader in einer Bearbeitungsansicht zeichnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skeleton_dock.py" line="184"/>
        <source>Show Cut: {0}</source>
        <translation>Schnitt zeigen: {0}</translation>
    </message>
</context>
<context>
    <name>SkinDock</name>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="50"/>
        <source>Skin Simulation</source>
        <translation>Hautsimulation</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="51"/>
        <source>Show or hide the skin simulation parameters</source>
        <translation>Die Parameter der Hautsimulation ein- oder ausblenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="106"/>
        <source>Show or hide every physics parameter of the skin (the thesis&apos;s window and the XPBD solver&apos;s)</source>
        <translation>Alle physikalischen Parameter der Haut zeigen oder verbergen (das Fenster der Arbeit und die des XPBD-Lösers)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="109"/>
        <source>Advanced</source>
        <translation>Erweitert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="145"/>
        <source>Material</source>
        <translation>Material</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="146"/>
        <source>What the skin is made of, and how the parts blend</source>
        <translation>Woraus die Haut besteht und wie die Teile ineinander übergehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="149"/>
        <source>A ready-made skin material: Stiff foam barely moves off the rig, Jelly wobbles behind it (sets the XPBD solver, softness, damping and sub-steps; one undo step)</source>
        <translation>Ein fertiges Hautmaterial: Fester Schaum weicht kaum vom Rig ab, Wackelpudding wabbelt hinterher (setzt XPBD-Löser, Weichheit, Dämpfung und Teilschritte; ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="153"/>
        <source>Stiff foam</source>
        <translation>Fester Schaum</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="153"/>
        <source>Soft foam</source>
        <translation>Weicher Schaum</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="154"/>
        <source>Latex</source>
        <translation>Latex</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="154"/>
        <source>Jelly</source>
        <translation>Wackelpudding</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="157"/>
        <source>Custom</source>
        <translation>Eigene</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="160"/>
        <source>Preset</source>
        <translation>Vorgabe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="161"/>
        <source>Blend width</source>
        <translation>Übergangsbreite</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="163"/>
        <source>How far the parts&apos; movements blend into each other across their borders, as a share of the puppet&apos;s size: small = crisp borders, large = smooth ones</source>
        <translation>Wie weit die Bewegungen der Teile über ihre Grenzen ineinander übergehen, als Anteil an der Größe der Puppe: klein = scharfe Grenzen, groß = weiche</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="166"/>
        <source>FFD at joints</source>
        <translation>FFD an Gelenken</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="167"/>
        <source>Free-form deformation lattices where two bones meet: the skin stretches outside a bend and compresses inside instead of creasing</source>
        <translation>Freiform-Deformationsgitter, wo zwei Knochen aufeinandertreffen: die Haut dehnt sich außen an einer Biegung und staucht sich innen, statt Falten zu werfen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="171"/>
        <source>Keep small separate pieces rigid</source>
        <translation>Kleine separate Teile starr halten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="172"/>
        <source>Separate small pieces of the mesh (eyes, buttons, teeth) move rigidly with their part instead of as skin: they never bend, wobble or sink</source>
        <translation>Kleine separate Teile des Netzes (Augen, Knöpfe, Zähne) bewegen sich starr mit ihrem Teil statt als Haut: Sie biegen, wackeln oder versinken nie</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="186"/>
        <source>Solver</source>
        <translation>Löser</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="187"/>
        <source>How the skin&apos;s springs are integrated</source>
        <translation>Wie die Federn der Haut integriert werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="189"/>
        <location filename="../app/widgets/docks/skin_dock.py" line="213"/>
        <source>Method</source>
        <translation>Verfahren</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="190"/>
        <source>XPBD (stable)</source>
        <translation>XPBD (stabil)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="191"/>
        <source>Euler</source>
        <translation>Euler</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="192"/>
        <source>Verlet</source>
        <translation>Verlet</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="193"/>
        <source>XPBD stays stable at any stiffness; Euler and Verlet are the thesis&apos;s</source>
        <translation>XPBD bleibt bei jeder Steifigkeit stabil; Euler und Verlet sind die der Arbeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="194"/>
        <source>Timestep</source>
        <translation>Zeitschritt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="195"/>
        <source>Integration step of the Euler and Verlet solvers</source>
        <translation>Integrationsschritt der Euler- und Verlet-Löser</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="196"/>
        <source>Spring velocity damping</source>
        <translation>Geschwindigkeitsdämpfung der Federn</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="198"/>
        <source>0 = springs swing freely, 1 = every swing is damped at once</source>
        <translation>0 = Federn schwingen frei, 1 = jede Schwingung wird sofort gedämpft</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="199"/>
        <source>Spring constant</source>
        <translation>Federkonstante</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="201"/>
        <source>Stiffness of the springs between the skin&apos;s masses</source>
        <translation>Steifigkeit der Federn zwischen den Massen der Haut</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="202"/>
        <source>Bone-spring length</source>
        <translation>Knochenfederlänge</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="204"/>
        <source>Rest length of the springs that hang the skin on the inner layer</source>
        <translation>Ruhelänge der Federn, an denen die Haut an der inneren Schicht hängt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="207"/>
        <source>Constraints</source>
        <translation>Einschränkungen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="208"/>
        <source>Keep every spring&apos;s length within a range</source>
        <translation>Die Länge jeder Feder in einem Bereich halten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="211"/>
        <source>Use constraints</source>
        <translation>Einschränkungen verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="212"/>
        <source>Keep spring lengths between the minimum and maximum below</source>
        <translation>Federlängen zwischen dem Minimum und Maximum unten halten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="215"/>
        <source>Use springs</source>
        <translation>Federn verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="216"/>
        <source>Use circumstance</source>
        <translation>Umstand verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="217"/>
        <source>Extra stiff springs push lengths back, or positions are projected</source>
        <translation>Zusätzliche steife Federn drücken die Längen zurück, oder die Positionen werden projiziert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="218"/>
        <source>Minimum spring length</source>
        <translation>Minimale Federlänge</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="220"/>
        <source>Shortest allowed spring, relative to its rest length</source>
        <translation>Kürzeste erlaubte Feder, relativ zu ihrer Ruhelänge</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="221"/>
        <source>Maximum spring length</source>
        <translation>Maximale Federlänge</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="223"/>
        <source>Longest allowed spring, relative to its rest length</source>
        <translation>Längste erlaubte Feder, relativ zu ihrer Ruhelänge</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="224"/>
        <source>Constraint loops</source>
        <translation>Einschränkungsdurchläufe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="226"/>
        <source>How often per step the lengths are corrected</source>
        <translation>Wie oft pro Schritt die Längen korrigiert werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="229"/>
        <location filename="../app/widgets/docks/skin_dock.py" line="234"/>
        <source>Gravity</source>
        <translation>Schwerkraft</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="230"/>
        <source>Let the skin sag under its weight</source>
        <translation>Die Haut unter ihrem Gewicht durchhängen lassen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="233"/>
        <source>Apply gravity</source>
        <translation>Schwerkraft anwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="233"/>
        <source>Pull the skin&apos;s masses down</source>
        <translation>Die Massen der Haut nach unten ziehen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="235"/>
        <source>Acceleration of gravity, units per second squared</source>
        <translation>Erdbeschleunigung, Einheiten pro Quadratsekunde</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="238"/>
        <source>XPBD</source>
        <translation>XPBD</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="239"/>
        <source>Parameters of the stable solver (beyond the thesis)</source>
        <translation>Parameter des stabilen Lösers (über die Arbeit hinaus)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="241"/>
        <source>Compliance</source>
        <translation>Nachgiebigkeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="243"/>
        <source>Inverse stiffness: 0 = rigid springs, larger = softer skin</source>
        <translation>Kehrwert der Steifigkeit: 0 = starre Federn, größer = weichere Haut</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="244"/>
        <source>Sub-steps</source>
        <translation>Teilschritte</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="245"/>
        <source>Solver steps per frame; more = stiffer and slower</source>
        <translation>Löserschritte pro Bild; mehr = steifer und langsamer</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="246"/>
        <source>Simulation rate</source>
        <translation>Simulationsrate</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="248"/>
        <source>Fixed rate of the physics, frames per second</source>
        <translation>Feste Rate der Physik, Bilder pro Sekunde</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="249"/>
        <source> Hz</source>
        <translation> Hz</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="357"/>
        <source>At these values a frame needs {0} steps; the skin takes {1} and moves at {2:.0f} % speed. Lower the spring constant or the timestep, or use XPBD.</source>
        <translation>Bei diesen Werten braucht ein Bild {0} Schritte; die Haut macht {1} und bewegt sich mit {2:.0f} % Geschwindigkeit. Federkonstante oder Zeitschritt verringern oder XPBD verwenden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="137"/>
        <source>Thesis Defaults</source>
        <translation>Vorgaben der Arbeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="138"/>
        <source>Reset every parameter to the thesis&apos;s defaults (one undo step)</source>
        <translation>Jeden Parameter auf die Vorgaben der Arbeit zurücksetzen (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="267"/>
        <source>Extra layers</source>
        <translation>Zusätzliche Schichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="269"/>
        <source>Fat or muscle shells of masses under the skin that lag behind a fast move and make the skin wobble (beyond the thesis); used from the next performance on</source>
        <translation>Fett- oder Muskelschichten aus Massen unter der Haut, die einer schnellen Bewegung nachhängen und die Haut wabbeln lassen (über die Arbeit hinaus); gilt ab der nächsten Aufführung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="274"/>
        <source>The extra layer to edit; the first hangs on the skin, each next one on the one before</source>
        <translation>Die zu bearbeitende Schicht; die erste hängt an der Haut, jede weitere an der davor</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="278"/>
        <source>Layer</source>
        <translation>Schicht</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="280"/>
        <source>Add Layer</source>
        <translation>Schicht hinzufügen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="281"/>
        <source>Add an extra layer of masses under the skin (one undo step)</source>
        <translation>Eine zusätzliche Schicht aus Massen unter der Haut hinzufügen (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="284"/>
        <source>Remove Layer</source>
        <translation>Schicht entfernen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="285"/>
        <source>Remove the chosen layer (one undo step)</source>
        <translation>Die gewählte Schicht entfernen (ein Rückgängig-Schritt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="291"/>
        <source>A name for the layer, such as fat or muscle</source>
        <translation>Ein Name für die Schicht, etwa Fett oder Muskel</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="295"/>
        <source>Name</source>
        <translation>Name</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="296"/>
        <source>Depth</source>
        <translation>Tiefe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="297"/>
        <source> × offset</source>
        <translation> × Abstand</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="298"/>
        <source>Where the layer&apos;s masses sit, in counterweight offsets from the skin; negative = under the skin</source>
        <translation>Wo die Massen der Schicht liegen, in Gegengewicht-Abständen von der Haut; negativ = unter der Haut</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="300"/>
        <source>Softness</source>
        <translation>Weichheit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="301"/>
        <source> ×</source>
        <translation> ×</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="302"/>
        <source>How much softer the layer&apos;s springs are than the bone springs</source>
        <translation>Wie viel weicher die Federn der Schicht sind als die Knochenfedern</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="303"/>
        <source>Mass</source>
        <translation>Masse</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="304"/>
        <source> × skin mass</source>
        <translation> × Hautmasse</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="305"/>
        <source>Weight of each of the layer&apos;s masses, in skin-vertex masses; heavier = more wobble</source>
        <translation>Gewicht jeder Masse der Schicht, in Hautpunkt-Massen; schwerer = mehr Wabbeln</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="307"/>
        <source>Damping</source>
        <translation>Dämpfung</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="308"/>
        <source> per 0.1 s</source>
        <translation> pro 0,1 s</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/skin_dock.py" line="309"/>
        <source>Share of the layer&apos;s velocity lost per 0.1 s: 0 = wobbles long, 1 = no wobble</source>
        <translation>Anteil der Geschwindigkeit der Schicht, der pro 0,1 s verloren geht: 0 = wabbelt lange, 1 = kein Wabbeln</translation>
    </message>
</context>
<context>
    <name>StartPage</name>
    <message>
        <location filename="../app/widgets/start_page.py" line="110"/>
        <source>Welcome to Puppet Studio</source>
        <translation>Willkommen im Puppet Studio</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="120"/>
        <source>&lt;h2&gt;Welcome to Puppet Studio&lt;/h2&gt;Rig any 3D model as a hand puppet and perform it live with the mouse or a data glove.</source>
        <translation>&lt;h2&gt;Willkommen im Puppet Studio&lt;/h2&gt;Riggen Sie ein beliebiges 3D-Modell als Handpuppe und spielen Sie es live mit der Maus oder einem Datenhandschuh.</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="124"/>
        <source>What the studio does</source>
        <translation>Was das Studio tut</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="128"/>
        <source>Open a bundled puppet</source>
        <translation>Eine mitgelieferte Puppe öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="129"/>
        <source>The sample puppets that come with the studio</source>
        <translation>Die Beispielpuppen, die mit dem Studio kommen</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="136"/>
        <source>Open the {0} puppet</source>
        <translation>Die Puppe {0} öffnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="149"/>
        <source>Open a Mesh…</source>
        <translation>Ein Netz öffnen…</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="150"/>
        <source>Make a new puppet from any mesh (.obj, .ply, .stl, .off, .gltf, .glb)</source>
        <translation>Aus einem beliebigen Netz eine neue Puppe machen (.obj, .ply, .stl, .off, .gltf, .glb)</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="152"/>
        <source>Mouth Puppet Assistant…</source>
        <translation>Maulpuppen-Assistent…</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="153"/>
        <source>Rig a talking mouth in one step: click the two mouth corners</source>
        <translation>Ein sprechendes Maul in einem Schritt riggen: die beiden Mundwinkel anklicken</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="155"/>
        <source>Calibrate the Glove…</source>
        <translation>Handschuh kalibrieren…</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="156"/>
        <source>Guided: open hand, fist, rest, each with a countdown</source>
        <translation>Geführt: offene Hand, Faust, Ruhe, jeweils mit Countdown</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="158"/>
        <source>Quick Start</source>
        <translation>Schnellstart</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="159"/>
        <source>The first steps, from rigging to export</source>
        <translation>Die ersten Schritte, vom Riggen bis zum Export</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="170"/>
        <source>Show this page at start</source>
        <translation>Diese Seite beim Start zeigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="172"/>
        <source>Off: the studio opens straight to the last layout (Help → Start Page brings it back)</source>
        <translation>Aus: das Studio öffnet direkt mit der letzten Anordnung (Hilfe → Startseite holt sie zurück)</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="178"/>
        <source>Close</source>
        <translation>Schließen</translation>
    </message>
    <message>
        <location filename="../app/widgets/start_page.py" line="180"/>
        <source>Go on with the puppet that is open</source>
        <translation>Mit der geöffneten Puppe weitermachen</translation>
    </message>
</context>
<context>
    <name>TimelineDock</name>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="80"/>
        <source>Timeline</source>
        <translation>Zeitleiste</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="81"/>
        <source>Show or hide the timeline: takes, playback, recording</source>
        <translation>Die Zeitleiste zeigen oder verbergen: Aufnahmen, Wiedergabe, Aufnehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="124"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="267"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="751"/>
        <source>Record</source>
        <translation>Aufnehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="125"/>
        <source>Layering</source>
        <translation>Ebenen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="126"/>
        <source>Record a take from the live performance</source>
        <translation>Eine Aufnahme von der Live-Performance machen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="127"/>
        <source>What the selected take drives when takes are layered</source>
        <translation>Was die ausgewählte Aufnahme steuert, wenn Aufnahmen übereinandergelegt werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="133"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="668"/>
        <source>Play</source>
        <translation>Abspielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="136"/>
        <source>Play or pause the take (re-simulated from what was recorded)</source>
        <translation>Die Aufnahme abspielen oder anhalten (aus dem Aufgenommenen neu simuliert)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="139"/>
        <source>To Start</source>
        <translation>Zum Anfang</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="141"/>
        <source>Go back to the start of the take</source>
        <translation>Zurück zum Anfang der Aufnahme</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="145"/>
        <source>Scrub through the take</source>
        <translation>Durch die Aufnahme scrubben</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="149"/>
        <source>Time in the take / its length; while the take is still being simulated, how much is ready</source>
        <translation>Zeit in der Aufnahme / ihre Länge; solange die Aufnahme noch simuliert wird, wie viel fertig ist</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="151"/>
        <source>Loop</source>
        <translation>Schleife</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="153"/>
        <source>Start again from the beginning at the end</source>
        <translation>Am Ende wieder von vorn beginnen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="158"/>
        <source>{0:g}×</source>
        <translation>{0:g}×</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="160"/>
        <source>Playback speed</source>
        <translation>Wiedergabegeschwindigkeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="179"/>
        <source>Takes</source>
        <translation>Aufnahmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="181"/>
        <source>The takes of this puppet</source>
        <translation>Die Aufnahmen dieser Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="185"/>
        <source>Select a take to play and export it; tick several to play them layered (top of the list at the bottom of the stack)</source>
        <translation>Eine Aufnahme auswählen, um sie abzuspielen und zu exportieren; mehrere ankreuzen, um sie übereinandergelegt abzuspielen (oben in der Liste liegt unten im Stapel)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="195"/>
        <source>Where the takes are kept</source>
        <translation>Wo die Aufnahmen aufbewahrt werden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="209"/>
        <source>Punch in</source>
        <translation>Einstanzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="211"/>
        <source>Use the selected take only between the two times</source>
        <translation>Die ausgewählte Aufnahme nur zwischen den beiden Zeiten verwenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="215"/>
        <source>Punch in from this second</source>
        <translation>Ab dieser Sekunde einstanzen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="217"/>
        <source>Punch out at this second</source>
        <translation>Bei dieser Sekunde aussteigen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="221"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="249"/>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="248"/>
        <source>Countdown </source>
        <translation>Countdown </translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="250"/>
        <source>Seconds to get ready before recording starts (the puppet goes back to rest meanwhile)</source>
        <translation>Sekunden zum Bereitmachen, bevor die Aufnahme beginnt (die Puppe kehrt währenddessen in die Ruhelage zurück)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="255"/>
        <source>Normal speed</source>
        <translation>Normale Geschwindigkeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="255"/>
        <source>Slow motion 1/{0}</source>
        <translation>Zeitlupe 1/{0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="257"/>
        <source>Act slowly, play back at normal speed: at 1/2 a second of take takes two seconds to perform</source>
        <translation>Langsam spielen, mit normaler Geschwindigkeit wiedergeben: bei 1/2 dauert eine Sekunde Aufnahme zwei Sekunden Spiel</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="270"/>
        <source>Start recording the armed channels from the glove (it is connected if it is not yet); press again to stop</source>
        <translation>Die scharfgeschalteten Kanäle vom Handschuh aufnehmen (er wird verbunden, falls er es noch nicht ist); erneut drücken zum Beenden</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="274"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="752"/>
        <source>Not recording</source>
        <translation>Keine Aufnahme</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="276"/>
        <source>Countdown and recorded take time</source>
        <translation>Countdown und aufgenommene Zeit</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="290"/>
        <source>Mouth</source>
        <translation>Maul</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="290"/>
        <source>Whole-puppet motion</source>
        <translation>Bewegung der ganzen Puppe</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="291"/>
        <source>Expressions (buttons)</source>
        <translation>Ausdrücke (Tasten)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="326"/>
        <source>Record “{0}” in the next take</source>
        <translation>„{0}“ in der nächsten Aufnahme aufnehmen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="328"/>
        <source>The selected take drives “{0}” when layered</source>
        <translation>Die ausgewählte Aufnahme steuert „{0}“, wenn Aufnahmen übereinanderliegen</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="342"/>
        <source>{0} (damaged)</source>
        <translation>{0} (beschädigt)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="347"/>
        <source>, slow motion 1/{0:g}</source>
        <translation>, Zeitlupe 1/{0:g}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="349"/>
        <source>, not saved</source>
        <translation>, nicht gespeichert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="350"/>
        <source>{0} · {1:.1f} s{2}{3}</source>
        <translation>{0} · {1:.1f} s{2}{3}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="352"/>
        <source>Recorded {0}; drives {1}</source>
        <translation>Aufgenommen {0}; steuert {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="367"/>
        <source>This puppet has no file yet: takes are kept in memory until you save the puppet.</source>
        <translation>Diese Puppe hat noch keine Datei: Aufnahmen bleiben im Speicher, bis Sie die Puppe speichern.</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="370"/>
        <source>Takes are saved in {0}</source>
        <translation>Aufnahmen werden in {0} gespeichert</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="413"/>
        <source>The take {0} could not be saved: {1}</source>
        <translation>Die Aufnahme {0} konnte nicht gespeichert werden: {1}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="445"/>
        <source>Some takes could not be saved: {0}</source>
        <translation>Einige Aufnahmen konnten nicht gespeichert werden: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="562"/>
        <location filename="../app/widgets/docks/timeline_dock.py" line="633"/>
        <source>The take cannot be played: {0}</source>
        <translation>Die Aufnahme kann nicht abgespielt werden: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="667"/>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="671"/>
        <source>No take</source>
        <translation>Keine Aufnahme gewählt</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="675"/>
        <source>{0:.2f} / {1:.2f} s</source>
        <translation>{0:.2f} / {1:.2f} s</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="677"/>
        <source> (simulating {0}%)</source>
        <translation> (wird simuliert: {0} %)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="725"/>
        <source>Arm at least one channel to record.</source>
        <translation>Mindestens einen Kanal zum Aufnehmen scharfschalten.</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="734"/>
        <source>Cannot record: {0}</source>
        <translation>Aufnahme nicht möglich: {0}</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="737"/>
        <source>Stop</source>
        <translation>Stopp</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="755"/>
        <source>Nothing was recorded (stopped in the countdown).</source>
        <translation>Nichts wurde aufgenommen (im Countdown beendet).</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="758"/>
        <source>Recorded {0} ({1:.1f} s)</source>
        <translation>{0} aufgenommen ({1:.1f} s)</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="766"/>
        <source>Recording in {0}…</source>
        <translation>Aufnahme in {0}…</translation>
    </message>
    <message>
        <location filename="../app/widgets/docks/timeline_dock.py" line="769"/>
        <source>● Recording {0:.1f} s</source>
        <translation>● Aufnahme {0:.1f} s</translation>
    </message>
</context>
<context>
    <name>ViewportPanel</name>
    <message>
        <location filename="../app/widgets/viewport.py" line="480"/>
        <source>The 3D view is unavailable on this system</source>
        <translation>Die 3D-Ansicht ist auf diesem System nicht verfügbar</translation>
    </message>
    <message>
        <location filename="../app/widgets/viewport.py" line="497"/>
        <source>No 3D view

{0}

The puppet can still be opened, edited and saved.</source>
        <translation>Keine 3D-Ansicht

{0}

Die Puppe kann trotzdem geöffnet, bearbeitet und gespeichert werden.</translation>
    </message>
</context>
<context>
    <name>Workspace</name>
    <message>
        <location filename="../app/widgets/workspaces.py" line="26"/>
        <source>Rig</source>
        <translation>Rig</translation>
    </message>
    <message>
        <location filename="../app/widgets/workspaces.py" line="27"/>
        <source>Perform</source>
        <translation>Spielen</translation>
    </message>
    <message>
        <location filename="../app/widgets/workspaces.py" line="32"/>
        <source>Build the puppet: skeleton, link options, skin and the three editing views</source>
        <translation>Die Puppe bauen: Skelett, Gelenkoptionen, Haut und die drei Bearbeitungsansichten</translation>
    </message>
    <message>
        <location filename="../app/widgets/workspaces.py" line="35"/>
        <source>Play the puppet: the glove, its calibration, the connection matrix, expressions and the timeline for takes</source>
        <translation>Die Puppe spielen: der Handschuh, seine Kalibrierung, die Verbindungsmatrix, Ausdrücke und die Zeitleiste für Aufnahmen</translation>
    </message>
</context>
<context>
    <name>export</name>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="168"/>
        <source>The folder {0} does not exist.</source>
        <translation>Der Ordner {0} existiert nicht.</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="171"/>
        <source>MP4 needs an even width and height.</source>
        <translation>MP4 braucht eine gerade Breite und Höhe.</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="173"/>
        <source>The folder {0} is not empty; choose a new folder for the PNG sequence.</source>
        <translation>Der Ordner {0} ist nicht leer; wählen Sie einen neuen Ordner für die PNG-Sequenz.</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="181"/>
        <source>Cannot export</source>
        <translation>Export nicht möglich</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="182"/>
        <source>The file {0} could not be written.</source>
        <translation>Die Datei {0} konnte nicht geschrieben werden.</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="198"/>
        <source>Exporting {0}</source>
        <translation>{0} wird exportiert</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="200"/>
        <source>Simulating the take…</source>
        <translation>Die Aufnahme wird simuliert…</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="201"/>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="239"/>
        <source>Writing the file…</source>
        <translation>Die Datei wird geschrieben…</translation>
    </message>
    <message>
        <location filename="../app/widgets/export_dialog.py" line="259"/>
        <source>Simulating and rendering the video…</source>
        <translation>Video wird simuliert und gerendert…</translation>
    </message>
</context>
</TS>
